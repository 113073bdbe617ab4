// Two species told apart by brightness alone (a monochrome camera, or two powders of one
// hue), split at the photo's own grey level.
//
// Nearest-level classification fails on such photos: a particle is shaded towards its rim,
// so the flanks of a light particle take the dark species' level. On the photo-style test
// heap through a grey camera, the profile's lit levels (BP 222, TAED 99, split near 160) read
// a BP fraction of 0.24 against a true 0.52. The species' grey levels in the photo, shaded
// flanks included, still form two groups, with a valley between them near 110: the split is
// put there, at the minimum-error threshold (Kittler & Illingworth, "Minimum error
// thresholding", Pattern Recognition 19, 1986) of the grey levels of the heap's particle
// pixels. Which species is the light one comes from the profile.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "analysis/colour_profile.hpp"

namespace analysis {

// Where the split comes from (`analyse --grey-threshold`): the photo's own minimum-error
// threshold (auto, the default for a profile whose two species differ in brightness only),
// the profile's nearest level (no split), or a grey level the user gives.
struct GreyThreshold {
  enum class Mode { Auto, Profile, Level } mode = Mode::Auto;
  int level = 0;  // Mode::Level: 0..254, the light species above it
  // "auto", "profile" or an integer 0..254; throws core::InputError("--grey-threshold")
  static GreyThreshold parse(const std::string& text);
};

// True for a profile of two species whose first colours differ in brightness only (parallel
// as RGB vectors: grey levels, or two shades of one hue).
bool differ_in_brightness_only(const ColourProfile& profile);

struct GreySplit {
  int threshold = 0;        // a pixel brighter than this goes to the light species
  std::string method;       // how the threshold was found
  std::size_t light = 0, dark = 1;  // species indices
  double gain = 0;          // auto: how much better two groups fit than one (minimum_error_threshold)
  std::int64_t split_px = 0, relabelled_px = 0;  // heap pixels of either species; of which relabelled
};

// The grey level (0..254) that splits a histogram of 256 levels with the least error, for two
// normal groups of any spreads (Kittler & Illingworth's criterion J, twice the mean negative
// log-likelihood per pixel of the two groups as split), each group at least 1 % of the
// count; nullopt if none does. Each group's spread is that of its truncated part, so for
// groups that overlap the split lies a few levels from where their densities cross.
// *gain gets J of one normal group minus J of the best split: ~0 for one group (shaded
// particles of one species included), 0.03-0.06 for a skewed or a flat one, 0.2-0.4 for the
// two species of the photo-style test heaps.
std::optional<int> minimum_error_threshold(const double (&histogram)[256], double* gain);

// The gain below which the heap's grey levels are not taken for two groups.
constexpr double kMinTwoGroupGain = 0.1;

// The grey level of a BGR pixel, as OpenCV's BGR2GRAY (0.299 R + 0.587 G + 0.114 B).
inline int grey_level(const cv::Vec3b& bgr) { return (bgr[2] * 4899 + bgr[1] * 9617 + bgr[0] * 1868 + 8192) >> 14; }

// Relabels the heap pixels labelled as either of the two species by their grey level: above
// the threshold the light species, else the dark one; an unclassified heap pixel above it is
// the light species too. For a profile that differ_in_brightness_only accepts. Mode::Auto
// throws core::InputError("--grey-threshold") when the heap's grey levels show no two groups
// (a gain below kMinTwoGroupGain) and says how to give a level instead.
GreySplit split_grey_levels(const cv::Mat3b& image, cv::Mat1b& labels, const cv::Mat1b& heap, const ColourProfile& profile,
                            const GreyThreshold& how);

}  // namespace analysis
