// Colour segmentation: every pixel becomes a species, background or unclassified.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "analysis/colour_profile.hpp"

namespace analysis {

// Nearest reference colour in CIELAB (optionally down-weighting lightness), through a
// 128³ look-up table over sRGB: each pixel costs one table read. The table quantises sRGB
// to 7 bits per channel, i.e. colours are classified by the centre of their 2×2×2 cell
// (at most ~1.5 CIELAB units away), which is far below any sensible rejection distance.
// A cell is computed the first time a pixel of its colour is met, so a photo pays for the
// colours it holds (typically a few hundred thousand cells), not for all 2 million.
class ColourClassifier {
 public:
  explicit ColourClassifier(const ColourProfile& profile);
  // The table for this profile, reused while the profile stays the same (a study or a test
  // analyses many images with one profile).
  static std::shared_ptr<const ColourClassifier> for_profile(const ColourProfile& profile);
  // Safe to call from several threads at once.
  std::uint8_t classify(std::uint8_t b, std::uint8_t g, std::uint8_t r) const {
    const std::size_t cell = (static_cast<std::size_t>(r >> 1) << 14) | (static_cast<std::size_t>(g >> 1) << 7) | (b >> 1);
    const std::uint8_t label = lut_[cell].load(std::memory_order_relaxed);
    return label != kNotYet ? label : fill(cell);
  }
  // bgr: CV_8UC3; roi: CV_8U mask (non-zero = analysed) or empty for all pixels.
  cv::Mat1b classify(const cv::Mat3b& bgr, const cv::Mat1b& roi) const;

 private:
  static constexpr std::size_t kCells = std::size_t{1} << 21;
  static constexpr std::uint8_t kNotYet = 252;  // no label uses it (labels.hpp)
  struct Ref {
    cv::Vec3f lab;
    std::uint8_t label;
  };
  std::uint8_t fill(std::size_t cell) const;
  std::unique_ptr<std::atomic<std::uint8_t>[]> lut_;
  std::vector<Ref> refs_;
  float lightness_weight_, reject2_;
};

// CIELAB (L 0..100) of an sRGB colour (components 0..1), D65.
cv::Vec3f srgb_to_lab(double r, double g, double b);
// CIELAB of an 8-bit sRGB colour (srgb_to_lab).
cv::Vec3f rgb_to_lab(const Rgb& c);

struct LabelCounts {
  std::vector<std::int64_t> species_px;  // (n_species)
  std::int64_t background_px = 0;
  std::int64_t unclassified_px = 0;
  std::int64_t roi_px = 0;
};
LabelCounts count_labels(const cv::Mat1b& labels, std::size_t n_species);

}  // namespace analysis
