#include "analysis/grey_levels.hpp"

#include <cmath>
#include <cstdio>

#include "analysis/labels.hpp"
#include "core/error.hpp"

namespace analysis {

GreyThreshold GreyThreshold::parse(const std::string& text) {
  GreyThreshold g;
  if (text == "auto") return g;
  if (text == "profile") {
    g.mode = Mode::Profile;
    return g;
  }
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < 0 || v > 254)
    throw core::InputError("--grey-threshold", "expected auto, profile or a grey level 0-254, got '" + text + "'");
  g.mode = Mode::Level;
  g.level = int(v);
  return g;
}

bool differ_in_brightness_only(const ColourProfile& profile) {
  if (profile.species.size() != 2 || profile.species[0].colours.empty() || profile.species[1].colours.empty()) return false;
  const Rgb &a = profile.species[0].colours[0], &b = profile.species[1].colours[0];
  double aa = 0, bb = 0, ab = 0;
  for (int k = 0; k < 3; ++k) aa += double(a[k]) * a[k], bb += double(b[k]) * b[k], ab += double(a[k]) * b[k];
  // sin² of the angle between them below 0.01 (about 6 degrees), as --unmix refuses
  return aa > 0 && bb > 0 && (aa * bb - ab * ab) / (aa * bb) < 0.01;
}

std::optional<int> minimum_error_threshold(const double (&h)[256], double* gain) {
  // prefix sums of the count, the level and its square: each split's two groups in O(1)
  double n[257] = {}, s[257] = {}, q[257] = {};
  for (int i = 0; i < 256; ++i) n[i + 1] = n[i] + h[i], s[i + 1] = s[i] + i * h[i], q[i + 1] = q[i] + double(i) * i * h[i];
  const double total = n[256];
  if (gain) *gain = 0;
  if (!(total > 0)) return std::nullopt;
  std::optional<int> best;
  double best_j = 0;
  for (int t = 0; t < 255; ++t) {
    const double w0 = n[t + 1], w1 = total - w0;
    if (w0 < 0.01 * total || w1 < 0.01 * total) continue;
    const double m0 = s[t + 1] / w0, m1 = (s[256] - s[t + 1]) / w1;
    const double v0 = q[t + 1] / w0 - m0 * m0, v1 = (q[256] - q[t + 1]) / w1 - m1 * m1;
    if (!(v0 > 0 && v1 > 0)) continue;
    const double p0 = w0 / total, p1 = w1 / total;
    // J(t) = 1 + 2 (P0 ln s0 + P1 ln s1) - 2 (P0 ln P0 + P1 ln P1), with ln s = ln v / 2
    const double j = 1 + p0 * std::log(v0) + p1 * std::log(v1) - 2 * (p0 * std::log(p0) + p1 * std::log(p1));
    if (!best || j < best_j) best = t, best_j = j;
  }
  // J of a single group, 1 + 2 ln s: J is twice the mean negative log-likelihood per pixel
  const double m = s[256] / total, v = q[256] / total - m * m;
  if (best && gain && v > 0) *gain = 1 + std::log(v) - best_j;
  return best;
}

GreySplit split_grey_levels(const cv::Mat3b& image, cv::Mat1b& labels, const cv::Mat1b& heap, const ColourProfile& profile,
                            const GreyThreshold& how) {
  GreySplit g;
  const auto level_of = [](const Rgb& c) { return grey_level(cv::Vec3b(c[2], c[1], c[0])); };
  if (level_of(profile.species[1].colours[0]) > level_of(profile.species[0].colours[0])) g.light = 1, g.dark = 0;
  const auto light = static_cast<std::uint8_t>(g.light), dark = static_cast<std::uint8_t>(g.dark);
  double histogram[256] = {};
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b* px = image.ptr<cv::Vec3b>(y);
    const std::uint8_t *hp = heap.ptr<std::uint8_t>(y), *l = labels.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x)
      if (hp[x] && (l[x] == light || l[x] == dark)) ++histogram[grey_level(px[x])];
  }
  if (how.mode == GreyThreshold::Mode::Level) {
    g.threshold = how.level;
    g.method = "the grey level given (--grey-threshold)";
  } else {
    const std::optional<int> t = minimum_error_threshold(histogram, &g.gain);
    if (!t || g.gain < kMinTwoGroupGain) {
      char d[32];
      std::snprintf(d, sizeof d, "%.3f", g.gain);
      throw core::InputError("--grey-threshold",
                             "auto finds no two groups in the grey levels of the heap's particles (two fit them no better "
                             "than one: gain " + std::string(d) + ", below 0.1): give the grey level above which a pixel is " +
                                 profile.species[g.light].name +
                                 " (--grey-threshold N), or classify by the profile's levels (--grey-threshold profile)");
    }
    g.threshold = *t;
    g.method = "minimum-error threshold (Kittler & Illingworth 1986) of the grey levels of the heap's particle pixels";
  }
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b* px = image.ptr<cv::Vec3b>(y);
    const std::uint8_t* hp = heap.ptr<std::uint8_t>(y);
    std::uint8_t* l = labels.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (!hp[x]) continue;
      const bool above = grey_level(px[x]) > g.threshold;
      // an unclassified heap pixel brighter than the split (beyond the light level's
      // rejection distance: a highlight) is the light species too; a darker one stays out
      if (l[x] == kUnclassified && above) {
        l[x] = light, ++g.split_px, ++g.relabelled_px;
        continue;
      }
      if (l[x] != light && l[x] != dark) continue;
      ++g.split_px;
      const std::uint8_t want = above ? light : dark;
      if (l[x] != want) l[x] = want, ++g.relabelled_px;
    }
  }
  return g;
}

}  // namespace analysis
