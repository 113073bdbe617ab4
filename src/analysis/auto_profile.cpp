#include "analysis/auto_profile.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/text.hpp"

namespace analysis {

std::string colour_name(const cv::Vec3f& lab) {
  const double L = lab[0], chroma = std::hypot(lab[1], lab[2]);
  double hue = std::atan2(lab[2], lab[1]) * 180.0 / M_PI;
  if (hue < 0) hue += 360;
  if (chroma < 12) return L > 60 ? "white" : L < 30 ? "black" : "grey";
  if (chroma < 28 && L > 65 && hue > 50 && hue < 110) return "beige";
  if (hue < 25 || hue >= 345) return "red";
  if (hue < 65) return L > 60 && chroma < 45 ? "beige" : "orange";
  if (hue < 105) return "yellow";
  if (hue < 200) return "green";
  if (hue < 240) return "cyan";
  if (hue < 310) return "blue";
  return "purple";
}

ColourProfile auto_profile(const cv::Mat3b& bgr, const cv::Mat1b& roi, const AutoProfileOptions& opt) {
  if (opt.species < 1 || opt.species > 8) throw core::InputError("--auto-species", "must be 1..8");
  std::vector<cv::Point> in_roi;
  cv::findNonZero(roi, in_roi);
  if (in_roi.size() < 100) throw core::InputError("--roi", "too few pixels to find colours automatically");
  const std::size_t step = std::max<std::size_t>(1, in_roi.size() / opt.max_samples);
  cv::Mat3f samples;
  std::vector<int> sample_y;
  for (std::size_t i = 0; i < in_roi.size(); i += step) {
    const cv::Vec3b c = bgr(in_roi[i]);
    samples.push_back(cv::Vec3f(c[0] / 255.f, c[1] / 255.f, c[2] / 255.f));
    sample_y.push_back(in_roi[i].y);
  }
  cv::Mat3f lab;
  cv::cvtColor(samples, lab, cv::COLOR_BGR2Lab);
  cv::Mat data = lab.reshape(1, lab.rows);
  const int k = opt.species + 1;
  cv::Mat best_labels, centres;
  cv::setRNGSeed(static_cast<int>(opt.seed));
  cv::kmeans(data, k, best_labels, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 0.01), 5,
             cv::KMEANS_PP_CENTERS, centres);

  // background: the cluster owning most of the top tenth of the ROI
  const cv::Rect box = cv::boundingRect(in_roi);
  const int top_limit = box.y + std::max(1, box.height / 10);
  std::vector<int> top_votes(k, 0);
  for (int i = 0; i < data.rows; ++i)
    if (sample_y[i] < top_limit) ++top_votes[best_labels.at<int>(i)];
  int background = static_cast<int>(std::max_element(top_votes.begin(), top_votes.end()) - top_votes.begin());
  const int votes = std::accumulate(top_votes.begin(), top_votes.end(), 0);
  if (votes == 0 || top_votes[background] * 2 < votes) {
    background = 0;
    for (int c = 1; c < k; ++c)
      if (centres.at<float>(c, 0) < centres.at<float>(background, 0)) background = c;
  }

  // rejection distance from the spread of each cluster
  std::vector<float> dist;
  for (int i = 0; i < data.rows; ++i) {
    const int c = best_labels.at<int>(i);
    const cv::Vec3f d = lab(i, 0) - cv::Vec3f(centres.at<float>(c, 0), centres.at<float>(c, 1), centres.at<float>(c, 2));
    dist.push_back(std::sqrt(d.dot(d)));
  }
  std::nth_element(dist.begin(), dist.begin() + dist.size() * 98 / 100, dist.end());
  const double reject = std::max(10.0, static_cast<double>(dist[dist.size() * 98 / 100]));

  // k-means always returns k clusters: a region with fewer colours (all particles, or one
  // species) has one colour split in two, their centres within the clusters' own spread
  auto centre = [&](int c) { return cv::Vec3f(centres.at<float>(c, 0), centres.at<float>(c, 1), centres.at<float>(c, 2)); };
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      const cv::Vec3f d = centre(a) - centre(b);
      const double apart = std::sqrt(d.dot(d));
      if (apart < reject)
        throw core::InputError("--profile auto",
                               "the region has fewer distinct colours than " + std::to_string(opt.species) +
                                   " species and a background: two clusters (" + colour_name(centre(a)) + " and " +
                                   colour_name(centre(b)) + ") are " + core::number_text(std::round(apart * 10) / 10) +
                                   " apart in CIELAB, within their spread (" + core::number_text(std::round(reject * 10) / 10) +
                                   "); is the region all particles, or one species? Give a region with background above the "
                                   "heap (--roi) or a colour profile (--profile FILE)");
    }

  auto to_rgb = [&](int c) {
    cv::Mat3f px(1, 1, cv::Vec3f(centres.at<float>(c, 0), centres.at<float>(c, 1), centres.at<float>(c, 2)));
    cv::cvtColor(px, px, cv::COLOR_Lab2BGR);
    const cv::Vec3f v = px(0, 0);
    auto q = [](float f) { return static_cast<std::uint8_t>(std::clamp(std::lround(f * 255.f), 0L, 255L)); };
    return Rgb{q(v[2]), q(v[1]), q(v[0])};
  };
  ColourProfile p;
  p.name = "auto";
  p.rejection_distance = std::round(reject * 10) / 10;
  p.background.push_back(to_rgb(background));
  std::map<std::string, int> used_names;
  for (int c = 0; c < k; ++c) {
    if (c == background) continue;
    SpeciesColours s;
    s.name = colour_name({centres.at<float>(c, 0), centres.at<float>(c, 1), centres.at<float>(c, 2)});
    if (used_names[s.name]++) s.name += "-" + std::to_string(used_names[s.name]);
    s.colours.push_back(to_rgb(c));
    s.diameter_mm = opt.diameter_mm;
    p.species.push_back(s);
  }
  std::sort(p.species.begin(), p.species.end(), [](auto& a, auto& b) { return a.name < b.name; });
  return p;
}

}  // namespace analysis
