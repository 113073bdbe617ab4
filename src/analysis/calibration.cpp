#include "analysis/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/text.hpp"

namespace analysis {
namespace {

Rgb json_rgb(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw core::InputError(where, "expected [r, g, b]");
  Rgb c{};
  for (int i = 0; i < 3; ++i) {
    const int v = j[i].get<int>();
    if (v < 0 || v > 255) throw core::InputError(where, "colour values must be 0..255");
    c[i] = static_cast<std::uint8_t>(v);
  }
  return c;
}

std::vector<cv::Point2d> transform(const std::vector<cv::Point2d>& pts, const cv::Matx33d& h) {
  std::vector<cv::Point2d> out;
  cv::perspectiveTransform(pts, out, cv::Mat(h));
  return out;
}

// Pixels whose centre lies inside the polygon (even-odd rule), by scanline: exact, unlike
// cv::fillPoly, which also takes the pixels the boundary touches (a bias of half a pixel all round).
cv::Mat1b polygon_mask(cv::Size size, const std::vector<cv::Point2d>& poly) {
  cv::Mat1b mask(size, 0);
  std::vector<double> xs;
  const std::size_t n = poly.size();
  for (int y = 0; y < size.height; ++y) {
    const double yc = y + 0.5;
    xs.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const cv::Point2d a = poly[i], b = poly[(i + 1) % n];
      if ((a.y <= yc) != (b.y <= yc)) xs.push_back(a.x + (yc - a.y) / (b.y - a.y) * (b.x - a.x));
    }
    std::sort(xs.begin(), xs.end());
    auto* row = mask.ptr<std::uint8_t>(y);
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // centres x + 0.5 in [xs[k], xs[k+1])
      const int x0 = std::max(0, static_cast<int>(std::ceil(xs[k] - 0.5)));
      const int x1 = std::min(size.width, static_cast<int>(std::ceil(xs[k + 1] - 0.5)));
      for (int x = x0; x < x1; ++x) row[x] = 255;
    }
  }
  return mask;
}

std::vector<cv::Point2d> box_rectangle(cv::Point2d origin, cv::Size2d box_mm, double mm_per_px) {
  const double w = box_mm.width / mm_per_px, h = box_mm.height / mm_per_px;
  return {origin, {origin.x + w, origin.y}, {origin.x + w, origin.y - h}, {origin.x, origin.y - h}};
}

}  // namespace

std::optional<Sidecar> find_sidecar(const std::filesystem::path& image) {
  auto path = image;
  path.replace_extension(".json");
  if (!std::filesystem::exists(path)) return std::nullopt;
  const std::string where = path.string();
  nlohmann::json j;
  try {
    std::ifstream in(path);
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw core::InputError(where, std::string("sidecar is not valid JSON: ") + e.what());
  }
  // a JSON beside an image that is not a sidecar (a ground-truth file, say) is ignored
  if (!j.is_object() || !j.contains("mm_per_px") || !j.contains("species")) return std::nullopt;
  Sidecar s;
  try {
    s.view = j.value("view", "");
    s.mm_per_px = j.at("mm_per_px").get<double>();
    if (!(s.mm_per_px > 0)) throw core::InputError(where + ": mm_per_px", "must be > 0");
    const auto& o = j.at("origin_px");
    s.origin_px = {o.at(0).get<double>(), o.at(1).get<double>()};
    if (j.contains("box_mm")) s.box_mm = cv::Size2d(j["box_mm"].at(0).get<double>(), j["box_mm"].at(1).get<double>());
    s.profile.name = "sidecar:" + path.filename().string();
    s.profile.rejection_distance = 12.0;  // renders carry exact colours; anything far off is an edge artefact
    for (std::size_t i = 0; i < j.at("species").size(); ++i) {
      const auto& sp = j["species"][i];
      const std::string key = where + ": species[" + std::to_string(i) + "]";
      SpeciesColours sc;
      sc.name = sp.at("name").get<std::string>();
      sc.colours.push_back(json_rgb(sp.at("colour"), key + ".colour"));
      sc.diameter_mm = sp.value("diameter_mm", 0.0);
      s.profile.species.push_back(sc);
    }
    if (j.contains("background")) s.profile.background.push_back(json_rgb(j["background"], where + ": background"));
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(where, std::string("malformed sidecar: ") + e.what());
  }
  s.profile.validate(where);
  return s;
}

Roi parse_roi(const std::string& text) {
  const std::string where = "--roi";
  Roi roi;
  roi.description = text;
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string args = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (kind == "circle") {
    const auto v = core::parse_doubles(args, where, 3);
    if (!(v[2] > 0)) throw core::InputError(where, "circle radius must be > 0");
    for (int i = 0; i < 360; ++i) {
      const double a = 2 * M_PI * i / 360.0;
      roi.polygon.emplace_back(v[0] + v[2] * std::cos(a), v[1] + v[2] * std::sin(a));
    }
  } else if (kind == "polygon") {
    for (const auto& p : core::parse_points(args, where)) roi.polygon.emplace_back(p[0], p[1]);
    if (roi.polygon.size() < 3) throw core::InputError(where, "a polygon needs at least 3 points");
  } else {
    throw core::InputError(where, "expected circle:CX,CY,R or polygon:\"x,y;x,y;...\", got '" + text + "'");
  }
  return roi;
}

namespace {

// The photo warped onto the box's rectangle, a band of rows at a time, each band as soon as
// the input rows it reads are decoded (await_rows, when the input is still being decoded).
// Always in the same bands, so that the result does not depend on whether it waited.
cv::Mat3b rectify_in_bands(const cv::Mat3b& input, const cv::Matx33d& homography, cv::Size size,
                           const std::function<bool(int)>& await_rows) {
  constexpr int kBand = 128;
  cv::Mat3b out(size);
  const cv::Matx33d back = homography.inv();
  for (int y0 = 0; y0 < size.height; y0 += kBand) {
    const int y1 = std::min(size.height, y0 + kBand);
    if (await_rows) {
      // the band's outline maps onto a convex quadrilateral whose corners bound the input it
      // reads (the box lies in front of the camera: w > 0); a bilinear sample reads one row on
      int need = input.rows;
      double y_max = 0;
      bool in_front = true;
      for (double x : {0.0, double(size.width)})
        for (double y : {double(y0), double(y1)}) {
          const cv::Vec3d p = back * cv::Vec3d(x, y, 1);
          in_front = in_front && p[2] > 0;
          if (p[2] > 0) y_max = std::max(y_max, p[1] / p[2]);
        }
      if (in_front) need = std::min(input.rows, int(std::ceil(y_max)) + 2);
      if (!await_rows(need)) return out;  // the caller's finish() reports the damage
    }
    const cv::Matx33d shift(1, 0, 0, 0, 1, -y0, 0, 0, 1);  // output rows counted from the band's top
    cv::Mat3b band = out.rowRange(y0, y1);
    cv::warpPerspective(input, band, cv::Mat(shift * homography), band.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  }
  return out;
}

}  // namespace

Calibrated calibrate(const cv::Mat3b& input, const CalibrationRequest& req) {
  Calibrated out;
  Calibration& cal = out.calibration;
  std::optional<std::vector<cv::Point2d>> default_roi;  // in analysed-image pixels
  if (req.corners) {
    const auto& c = *req.corners;
    if (c.size() != 4) throw core::InputError("--corners", "needs four corners: bottom-left; bottom-right; top-right; top-left");
    if (!req.box_mm) throw core::InputError("--box-mm", "needed with --corners (box interior width,height in mm)");
    if (!(req.box_mm->width > 0 && req.box_mm->height > 0)) throw core::InputError("--box-mm", "sizes must be > 0");
    for (const auto& p : c)
      if (p.x < 0 || p.y < 0 || p.x > input.cols || p.y > input.rows)
        throw core::InputError("--corners", "corner (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
                                                ") is outside the " + std::to_string(input.cols) + "x" +
                                                std::to_string(input.rows) + " image");
    std::vector<cv::Point2f> quad(c.begin(), c.end());
    if (!cv::isContourConvex(quad) || std::abs(cv::contourArea(quad)) < 16)
      throw core::InputError("--corners", "the corners do not form a convex quadrilateral (order: BL; BR; TR; TL)");
    const double w = req.box_mm->width, h = req.box_mm->height;
    // keep the photo's finest resolution unless the user asks for a scale
    double mmpp = std::min({w / cv::norm(c[1] - c[0]), w / cv::norm(c[2] - c[3]), h / cv::norm(c[3] - c[0]),
                            h / cv::norm(c[2] - c[1])});
    if (req.mm_per_px) mmpp = *req.mm_per_px;
    if (!(mmpp > 0)) throw core::InputError("--mm-per-px", "must be > 0");
    const cv::Size size(static_cast<int>(std::lround(w / mmpp)), static_cast<int>(std::lround(h / mmpp)));
    if (size.width < 4 || size.height < 4 || size.area() > 400'000'000)
      throw core::InputError("--mm-per-px", "gives an unusable rectified image size");
    const std::vector<cv::Point2f> dst = {{0.f, float(size.height)}, {float(size.width), float(size.height)},
                                          {float(size.width), 0.f}, {0.f, 0.f}};
    cal.homography = cv::Matx33d(cv::getPerspectiveTransform(quad, dst));
    out.image = rectify_in_bands(input, *cal.homography, size, req.await_rows);
    cal.method = "corners";
    cal.mm_per_px = mmpp;
    cal.origin_px = {0.0, double(size.height)};
    cal.box_mm = req.box_mm;
    default_roi = box_rectangle(cal.origin_px, *req.box_mm, mmpp);
  } else if (req.mm_per_px) {
    if (!(*req.mm_per_px > 0)) throw core::InputError("--mm-per-px", "must be > 0");
    out.image = input;
    cal.method = "mm-per-px";
    cal.mm_per_px = *req.mm_per_px;
    cal.origin_px = req.origin_px.value_or(cv::Point2d(0.0, double(input.rows)));
    // a box corner more than the image's own size off the image is a typo, and would overflow
    // the pixel arithmetic of the bins
    if (std::abs(cal.origin_px.x - input.cols / 2.0) > 1.5 * input.cols || std::abs(cal.origin_px.y - input.rows / 2.0) > 1.5 * input.rows)
      throw core::InputError("--origin-px", "lies more than the image's size outside the " + std::to_string(input.cols) + " x " +
                                                std::to_string(input.rows) + " px image");
    if (req.box_mm) {
      cal.box_mm = req.box_mm;
      default_roi = box_rectangle(cal.origin_px, *req.box_mm, cal.mm_per_px);
    }
  } else if (req.sidecar) {
    out.image = input;
    cal.method = "sidecar";
    cal.mm_per_px = req.sidecar->mm_per_px;
    cal.origin_px = req.sidecar->origin_px;
    cal.box_mm = req.sidecar->box_mm;
    if (cal.box_mm) default_roi = box_rectangle(cal.origin_px, *cal.box_mm, cal.mm_per_px);
  } else {
    throw core::InputError("--mm-per-px",
                           "no calibration: give --mm-per-px, or --corners with --box-mm, or analyse a render with its sidecar");
  }

  if (req.roi) {
    auto poly = req.roi->polygon;
    if (cal.homography) poly = transform(poly, *cal.homography);
    out.roi = polygon_mask(out.image.size(), poly);
    cal.roi_description = req.roi->description;
    if (cv::countNonZero(out.roi) == 0) throw core::InputError("--roi", "the region of interest lies outside the image");
  } else if (default_roi) {
    out.roi = polygon_mask(out.image.size(), *default_roi);
    cal.roi_description = "box interior";
    if (cv::countNonZero(out.roi) == 0) throw core::InputError("--box-mm", "the box interior lies outside the image");
  } else {
    out.roi = cv::Mat1b(out.image.size(), 255);
    cal.roi_description = "whole image";
  }
  return out;
}

cv::Mat1b warp_like(const cv::Mat1b& input, const Calibration& cal, cv::Size analysed_size) {
  if (!cal.homography) return input;
  cv::Mat1b out;
  cv::warpPerspective(input, out, cv::Mat(*cal.homography), analysed_size, cv::INTER_NEAREST, cv::BORDER_CONSTANT);
  return out;
}

}  // namespace analysis
