#include "analysis/box_corners.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace analysis {
namespace {

constexpr double kMinImageShare = 0.10;  // of the image the interior must cover
constexpr double kMaxSideRms = 2.0;      // px: boundary pixels about a side's line
constexpr double kFillLo = 0.97, kFillHi = 1.03;

[[noreturn]] void refuse(const std::string& why) {
  throw core::InputError("--corners", "auto: no box interior found with confidence (" + why +
                                          "); give the corners as \"x,y;x,y;x,y;x,y\"");
}

std::string px(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

// A line as a point and a unit direction.
struct Line {
  cv::Point2d p, d;
};

cv::Point2d meet(const Line& a, const Line& b) {
  const double det = a.d.x * (-b.d.y) - a.d.y * (-b.d.x);
  if (std::abs(det) < 1e-9) refuse("two sides are parallel");
  const cv::Point2d r = b.p - a.p;
  const double t = (r.x * (-b.d.y) - r.y * (-b.d.x)) / det;
  return a.p + t * a.d;
}

// The interior, coarsely, on a copy at most kCoarseSide px across: the dark backing (below
// Otsu's threshold of the grey levels) and the heap (textured: particles of two colours),
// against walls, frame and room that are bright and smooth. The texture is the local
// standard deviation over a window of radius r; a window straddling an edge also reads as
// texture, so that set is eroded by r. The largest piece, its holes filled.
constexpr int kCoarseSide = 640;
cv::Mat1b interior_mask(const cv::Mat1b& grey) {
  cv::Mat1b dark;
  cv::threshold(grey, dark, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
  const int r = 2;
  cv::Mat1f g, mean, sq;
  grey.convertTo(g, CV_32F);
  cv::blur(g, mean, {2 * r + 1, 2 * r + 1});
  cv::blur(g.mul(g), sq, {2 * r + 1, 2 * r + 1});
  cv::Mat1f var = sq - mean.mul(mean);
  cv::Mat1b textured = var > 15.0f * 15.0f;
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, {2 * r + 1, 2 * r + 1});
  cv::erode(textured, textured, k);
  cv::Mat1b m = dark | textured;
  cv::morphologyEx(m, m, cv::MORPH_CLOSE, k);
  cv::morphologyEx(m, m, cv::MORPH_OPEN, k);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(m, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) refuse("nothing dark or textured: no backing and no heap");
  const auto biggest = std::max_element(contours.begin(), contours.end(),
                                        [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
  cv::Mat1b out(grey.size(), std::uint8_t(0));
  cv::drawContours(out, std::vector<std::vector<cv::Point>>{*biggest}, 0, cv::Scalar(255), cv::FILLED);
  return out;
}

// A side refined on the full-size image: at points along the coarse side, the position of
// the strongest grey-level step across it (within `reach` px), to a tenth of a pixel; then a
// line through those positions, refitted once without the points far from it.
struct Refined {
  Line line;
  double rms = 0;
  std::size_t points = 0;
};
Refined refine_side(const cv::Mat1f& grey, cv::Point2d a, cv::Point2d b, cv::Point2d centre, double reach) {
  const double len = cv::norm(b - a);
  const cv::Point2d d = (b - a) / len, n(-d.y, d.x);
  const int samples = std::max(20, static_cast<int>(len / 4));
  const bool outward_positive = (0.5 * (a + b) - centre).dot(n) > 0;  // +n points out of the box
  std::vector<cv::Point2f> pts;
  const int half = static_cast<int>(std::ceil(reach));
  for (int s = 0; s < samples; ++s) {
    const double t = 0.1 + 0.8 * (s + 0.5) / samples;  // away from the corners
    const cv::Point2d c = a + t * len * d;
    // the profile across the side, each value averaged over 5 px along it
    std::vector<double> prof;
    for (int k = -half - 1; k <= half + 1; ++k) {
      double v = 0;
      int cnt = 0;
      for (int u = -2; u <= 2; ++u) {
        const cv::Point2d q = c + double(k) * n + double(u) * d;
        const int x = cvRound(q.x), y = cvRound(q.y);
        if (x < 0 || y < 0 || x >= grey.cols || y >= grey.rows) continue;
        // bilinear, so the step is found between pixels
        const double fx = q.x - std::floor(q.x), fy = q.y - std::floor(q.y);
        const int x0 = std::clamp(int(std::floor(q.x)), 0, grey.cols - 2), y0 = std::clamp(int(std::floor(q.y)), 0, grey.rows - 2);
        v += (1 - fx) * (1 - fy) * grey(y0, x0) + fx * (1 - fy) * grey(y0, x0 + 1) + (1 - fx) * fy * grey(y0 + 1, x0) +
             fx * fy * grey(y0 + 1, x0 + 1);
        ++cnt;
      }
      prof.push_back(cnt ? v / cnt : std::nan(""));
    }
    // the wall's edge is the first clear step coming in from outside (the walls and frame are
    // smooth); further in, steps between particles of the heap can be larger
    const int n_prof = static_cast<int>(prof.size());
    std::vector<double> grad(n_prof, 0.0);
    double max_g = 0;
    for (int k = 1; k + 1 < n_prof; ++k) {
      grad[k] = std::abs(prof[k + 1] - prof[k - 1]);
      if (!std::isfinite(grad[k])) grad[k] = 0;
      max_g = std::max(max_g, grad[k]);
    }
    if (max_g < 20) continue;  // no clear edge here
    const double clear = std::max(20.0, 0.35 * max_g);
    int best = -1;
    for (int step = 0; step + 2 < n_prof; ++step) {
      const int k = outward_positive ? n_prof - 2 - step : 1 + step;
      if (grad[k] >= clear) {
        best = k;
        // up the slope to the step's own peak
        const int dir = outward_positive ? -1 : 1;
        while (best + dir > 0 && best + dir < n_prof - 1 && grad[best + dir] > grad[best]) best += dir;
        break;
      }
    }
    if (best < 2 || best + 2 >= n_prof) continue;
    const double best_g = grad[best];
    // sub-pixel: the peak of the gradient through its neighbours (a parabola)
    const double gm = grad[best - 1], gp = grad[best + 1];
    const double denom = gm - 2 * best_g + gp;
    const double off = std::abs(denom) > 1e-9 ? std::clamp(0.5 * (gm - gp) / denom, -0.5, 0.5) : 0.0;
    const double k = best - half - 1 + off;
    const cv::Point2d e = c + k * n;
    pts.emplace_back(float(e.x), float(e.y));
  }
  Refined r;
  if (pts.size() < 10) return r;
  auto fit = [&](const std::vector<cv::Point2f>& p) {
    cv::Vec4f f;
    cv::fitLine(p, f, cv::DIST_L2, 0, 0.001, 0.001);
    return Line{{f[2], f[3]}, {f[0], f[1]}};
  };
  auto residual = [](const Line& l, cv::Point2f p) { return (cv::Point2d(p) - l.p).dot(cv::Point2d(-l.d.y, l.d.x)); };
  Line l = fit(pts);
  // edges found on a particle instead of the wall: dropped when beyond 3 median deviations
  std::vector<double> dev;
  for (const auto& p : pts) dev.push_back(std::abs(residual(l, p)));
  std::vector<double> sorted = dev;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double cut = std::max(0.75, 3 * sorted[sorted.size() / 2]);
  std::vector<cv::Point2f> kept;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (dev[i] <= cut) kept.push_back(pts[i]);
  if (kept.size() < 10) return r;
  l = fit(kept);
  double ss = 0;
  for (const auto& p : kept) ss += std::pow(residual(l, p), 2);
  r.line = l;
  r.rms = std::sqrt(ss / double(kept.size()));
  r.points = kept.size();
  return r;
}

}  // namespace

std::string FoundBox::text() const {
  std::string s;
  for (std::size_t i = 0; i < corners.size(); ++i) s += (i ? ";" : "") + px(corners[i].x) + "," + px(corners[i].y);
  return s;
}

FoundBox find_box_corners(const cv::Mat3b& image) {
  if (image.empty()) refuse("empty image");
  cv::Mat1b grey_full;
  cv::cvtColor(image, grey_full, cv::COLOR_BGR2GRAY);
  const double f = std::min(1.0, double(kCoarseSide) / std::max(image.cols, image.rows));
  cv::Mat1b grey;
  cv::resize(grey_full, grey, cv::Size(), f, f, cv::INTER_AREA);
  const cv::Mat1b mask = interior_mask(grey);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const auto& outline = contours.front();
  const double area = cv::countNonZero(mask);
  if (area < kMinImageShare * double(mask.total()))
    refuse("the largest dark or textured region covers " + px(100 * area / double(mask.total())) + " % of the image");
  // four vertices from the hull, loosening the tolerance until there are four
  std::vector<cv::Point> hull, quad;
  cv::convexHull(outline, hull);
  const double perimeter = cv::arcLength(hull, true);
  for (double eps = 0.005; eps <= 0.08 && quad.size() != 4; eps *= 1.25) cv::approxPolyDP(hull, quad, eps * perimeter, true);
  if (quad.size() != 4) refuse("the region's outline is not a quadrilateral");
  std::vector<cv::Point2f> coarse(quad.begin(), quad.end());
  const double fill = area / std::abs(cv::contourArea(coarse));
  if (fill < kFillLo || fill > kFillHi)
    refuse("the region fills " + px(100 * fill) + " % of its quadrilateral: something spills past the walls or cuts in");
  // each side refined on the full-size image, within a few coarse pixels of where it was found
  cv::Mat1f g;
  grey_full.convertTo(g, CV_32F);
  const double reach = 3.0 / f + 2;
  std::vector<Line> lines;
  std::vector<double> rms;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = cv::Point2d(quad[i]) / f, b = cv::Point2d(quad[(i + 1) % 4]) / f;
    cv::Point2d centre(0, 0);
    for (const auto& q : quad) centre += cv::Point2d(q) / (4 * f);
    const Refined r = refine_side(g, a, b, centre, reach);
    if (r.points == 0) refuse("no clear edge along a side near (" + px((a.x + b.x) / 2) + ", " + px((a.y + b.y) / 2) + ")");
    if (r.rms > kMaxSideRms) refuse("a side is not straight: its edge lies " + px(r.rms) + " px about its line");
    lines.push_back(r.line);
    rms.push_back(r.rms);
  }
  // OpenCV's coordinates put pixel centres on whole numbers; --corners (like the bins) puts
  // pixel edges there, a pixel's centre at +0.5
  std::vector<cv::Point2d> corners;
  for (int i = 0; i < 4; ++i) corners.push_back(meet(lines[(i + 3) % 4], lines[i]) + cv::Point2d(0.5, 0.5));
  for (const auto& c : corners)
    if (c.x < 0 || c.y < 0 || c.x > image.cols || c.y > image.rows)
      refuse("a corner falls outside the image (" + px(c.x) + ", " + px(c.y) + ")");
  std::vector<cv::Point2f> poly(corners.begin(), corners.end());
  if (!cv::isContourConvex(poly)) refuse("the quadrilateral is not convex");
  FoundBox box;
  box.fill = fill;
  // order: bottom-left, bottom-right, top-right, top-left (image rows grow downwards)
  std::vector<int> idx{0, 1, 2, 3};
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return corners[a].y > corners[b].y; });
  const int bl = corners[idx[0]].x < corners[idx[1]].x ? idx[0] : idx[1], br = bl == idx[0] ? idx[1] : idx[0];
  const int tl = corners[idx[2]].x < corners[idx[3]].x ? idx[2] : idx[3], tr = tl == idx[2] ? idx[3] : idx[2];
  box.corners = {corners[bl], corners[br], corners[tr], corners[tl]};
  // side i joins corner i (where lines i - 1 and i meet) and corner i + 1
  auto side_between = [&](int a, int b) {
    for (int i = 0; i < 4; ++i)
      if ((i == a && (i + 1) % 4 == b) || (i == b && (i + 1) % 4 == a)) return rms[i];
    return std::nan("");
  };
  box.side_rms_px = {side_between(bl, br), side_between(br, tr), side_between(tr, tl), side_between(tl, bl)};
  return box;
}

}  // namespace analysis
