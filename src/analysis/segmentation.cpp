#include "analysis/segmentation.hpp"

#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <opencv2/imgproc.hpp>

#include "analysis/labels.hpp"

namespace analysis {

cv::Vec3f rgb_to_lab(const Rgb& c) {
  cv::Mat3f px(1, 1, cv::Vec3f(c[2] / 255.f, c[1] / 255.f, c[0] / 255.f));
  cv::Mat3f lab;
  cv::cvtColor(px, lab, cv::COLOR_BGR2Lab);
  return lab(0, 0);
}

namespace {

// CIELAB of every 7-bit cell centre, laid out in the LUT's own index order (r, g, b), converted
// at once; the same for every profile, so computed once per process
const cv::Mat3f& cell_centres_lab() {
  static const cv::Mat3f lab = [] {
    cv::Mat3f grid(1 << 14, 1 << 7);
    for (int r = 0; r < 128; ++r)
      for (int g = 0; g < 128; ++g)
        for (int b = 0; b < 128; ++b)
          grid((r << 7) | g, b) = cv::Vec3f(((b << 1) | 1) / 255.f, ((g << 1) | 1) / 255.f, ((r << 1) | 1) / 255.f);
    cv::Mat3f out;
    cv::cvtColor(grid, out, cv::COLOR_BGR2Lab);
    return out;
  }();
  return lab;
}

}  // namespace

std::shared_ptr<const ColourClassifier> ColourClassifier::for_profile(const ColourProfile& profile) {
  static std::mutex mutex;
  static std::string last_key;
  static std::shared_ptr<const ColourClassifier> last;
  const std::string key = profile.to_toml();
  std::lock_guard lock(mutex);
  if (!last || key != last_key) {
    last = std::make_shared<const ColourClassifier>(profile);
    last_key = key;
  }
  return last;
}

ColourClassifier::ColourClassifier(const ColourProfile& profile) : lut_(std::size_t{1} << 21) {
  struct Ref {
    cv::Vec3f lab;
    std::uint8_t label;
  };
  std::vector<Ref> refs;
  for (std::size_t s = 0; s < profile.species.size(); ++s)
    for (const auto& c : profile.species[s].colours) refs.push_back({rgb_to_lab(c), static_cast<std::uint8_t>(s)});
  for (const auto& c : profile.background) refs.push_back({rgb_to_lab(c), kBackground});

  const cv::Mat3f& lab = cell_centres_lab();
  const float wl = static_cast<float>(profile.lightness_weight);
  const float reject2 = static_cast<float>(profile.rejection_distance * profile.rejection_distance);
  const auto* px = lab.ptr<cv::Vec3f>(0);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(lut_.size()); ++i) {
    float best = std::numeric_limits<float>::max();
    std::uint8_t label = kUnclassified;
    for (const auto& ref : refs) {
      const cv::Vec3f d = px[i] - ref.lab;
      const float dist2 = wl * d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (dist2 < best) {
        best = dist2;
        label = ref.label;
      }
    }
    lut_[static_cast<std::size_t>(i)] = best <= reject2 ? label : kUnclassified;
  }
}

cv::Mat1b ColourClassifier::classify(const cv::Mat3b& bgr, const cv::Mat1b& roi) const {
  cv::Mat1b labels(bgr.size());
#pragma omp parallel for schedule(static)
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(y);
    const std::uint8_t* m = roi.empty() ? nullptr : roi.ptr<std::uint8_t>(y);
    std::uint8_t* out = labels.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x)
      out[x] = (m && !m[x]) ? kOutsideRoi : classify(in[x][0], in[x][1], in[x][2]);
  }
  return labels;
}

LabelCounts count_labels(const cv::Mat1b& labels, std::size_t n_species) {
  std::vector<std::int64_t> hist(256, 0);
  for (int y = 0; y < labels.rows; ++y) {
    const std::uint8_t* p = labels.ptr<std::uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) ++hist[p[x]];
  }
  LabelCounts c;
  c.species_px.assign(hist.begin(), hist.begin() + static_cast<std::ptrdiff_t>(n_species));
  c.background_px = hist[kBackground];
  c.unclassified_px = hist[kUnclassified];
  c.roi_px = labels.total() - hist[kOutsideRoi];
  return c;
}

}  // namespace analysis
