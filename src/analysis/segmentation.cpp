#include "analysis/segmentation.hpp"

#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "analysis/labels.hpp"

namespace analysis {

static_assert(kMaxSpecies < 252 && kOutsideRoi > 252, "the classifier marks cells not yet computed with 252");

namespace {

// sRGB (0..1) to linear light, the IEC 61966-2-1 curve
double linear(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }
double lab_f(double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; }

}  // namespace

// CIELAB of sRGB, D65: the CIE formulas with OpenCV's matrix and white point, in double
// (OpenCV's own float converter is tabulated and up to half a unit off)
cv::Vec3f srgb_to_lab(double r, double g, double b) {
  const double lr = linear(r), lg = linear(g), lb = linear(b);
  const double x = (0.412453 * lr + 0.357580 * lg + 0.180423 * lb) / 0.950456;
  const double y = 0.212671 * lr + 0.715160 * lg + 0.072169 * lb;
  const double z = (0.019334 * lr + 0.119193 * lg + 0.950227 * lb) / 1.088754;
  const double fx = lab_f(x), fy = lab_f(y), fz = lab_f(z);
  const double l = y > 0.008856 ? 116.0 * fy - 16.0 : 903.3 * y;
  return {static_cast<float>(l), static_cast<float>(500.0 * (fx - fy)), static_cast<float>(200.0 * (fy - fz))};
}

cv::Vec3f rgb_to_lab(const Rgb& c) { return srgb_to_lab(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0); }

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

ColourClassifier::ColourClassifier(const ColourProfile& profile)
    : lut_(new std::atomic<std::uint8_t>[kCells]),
      lightness_weight_(static_cast<float>(profile.lightness_weight)),
      reject2_(static_cast<float>(profile.rejection_distance * profile.rejection_distance)) {
  for (std::size_t s = 0; s < profile.species.size(); ++s)
    for (const auto& c : profile.species[s].colours) refs_.push_back({rgb_to_lab(c), static_cast<std::uint8_t>(s)});
  for (const auto& c : profile.background) refs_.push_back({rgb_to_lab(c), kBackground});
  for (std::size_t i = 0; i < kCells; ++i) lut_[i].store(kNotYet, std::memory_order_relaxed);
}

std::uint8_t ColourClassifier::fill(std::size_t cell) const {
  // the cell's centre: 7-bit r, g, b as laid out by classify's index
  const auto centre = [](std::size_t v) { return double((v << 1) | 1) / 255.0; };
  const cv::Vec3f lab = srgb_to_lab(centre(cell >> 14), centre((cell >> 7) & 127), centre(cell & 127));
  float best = std::numeric_limits<float>::max();
  std::uint8_t label = kUnclassified;
  for (const auto& ref : refs_) {
    const cv::Vec3f d = lab - ref.lab;
    const float dist2 = lightness_weight_ * d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (dist2 < best) {
      best = dist2;
      label = ref.label;
    }
  }
  label = best <= reject2_ ? label : kUnclassified;
  // threads meeting the same new colour compute the same label: whichever store lands is right
  lut_[cell].store(label, std::memory_order_relaxed);
  return label;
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

namespace {

// Two species: the five labels a pixel can have counted by comparisons the compiler
// vectorises (a histogram's increments wait on each other through memory). False when some
// pixel holds another label.
bool count_two_species(const cv::Mat1b& labels, LabelCounts& c) {
  std::int64_t first = 0, second = 0, outside = 0, background = 0, unclassified = 0;
#pragma omp parallel for schedule(static) reduction(+ : first, second, outside, background, unclassified)
  for (int y = 0; y < labels.rows; ++y) {
    const std::uint8_t* p = labels.ptr<std::uint8_t>(y);
    int n0 = 0, n1 = 0, no = 0, nb = 0, nu = 0;
    for (int x = 0; x < labels.cols; ++x) {
      const std::uint8_t l = p[x];
      n0 += l == 0, n1 += l == 1, no += l == kOutsideRoi, nb += l == kBackground, nu += l == kUnclassified;
    }
    first += n0, second += n1, outside += no, background += nb, unclassified += nu;
  }
  if (first + second + outside + background + unclassified != static_cast<std::int64_t>(labels.total())) return false;
  c.species_px = {first, second};
  c.background_px = background;
  c.unclassified_px = unclassified;
  c.roi_px = static_cast<std::int64_t>(labels.total()) - outside;
  return true;
}

}  // namespace

LabelCounts count_labels(const cv::Mat1b& labels, std::size_t n_species) {
  if (LabelCounts two; n_species == 2 && count_two_species(labels, two)) return two;
  std::vector<std::int64_t> hist(256, 0);
#pragma omp parallel
  {
    // four histograms per thread, so runs of one label do not wait on their own increments
    std::vector<std::int64_t> h(4 * 256, 0);
#pragma omp for schedule(static) nowait
    for (int y = 0; y < labels.rows; ++y) {
      const std::uint8_t* p = labels.ptr<std::uint8_t>(y);
      int x = 0;
      for (; x + 4 <= labels.cols; x += 4) ++h[p[x]], ++h[256 + p[x + 1]], ++h[512 + p[x + 2]], ++h[768 + p[x + 3]];
      for (; x < labels.cols; ++x) ++h[p[x]];
    }
#pragma omp critical
    for (int k = 0; k < 256; ++k) hist[k] += h[k] + h[256 + k] + h[512 + k] + h[768 + k];
  }
  LabelCounts c;
  c.species_px.assign(hist.begin(), hist.begin() + static_cast<std::ptrdiff_t>(n_species));
  c.background_px = hist[kBackground];
  c.unclassified_px = hist[kUnclassified];
  c.roi_px = labels.total() - hist[kOutsideRoi];
  return c;
}

}  // namespace analysis
