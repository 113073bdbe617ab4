// Boundary pixels split by their colour shares (`analyse --unmix`), for two species.
//
// Pixel classification alone loses the rims of particles where the two species touch (blur
// and shading there give colours near neither reference) but keeps them where a species
// touches itself, so a species loses most where it is the minority and every bin's deviation
// from the mean reads larger than it is: a photo-style render analysed through its corners
// read a per-bin gain of 1.17-1.30 (bench/photo_bias.sh). Unmixing models a pixel as
// v = s1 A + s2 B, A and B the species' lit colours (their first profile colours), solves for
// the shares by least squares and gives the pixel to the species with the larger one. The
// shares do not depend on the shading (a shaded particle scales both), and for a symmetric
// blur the half-and-half point is the true edge.
#pragma once
#include <cstdint>

#include <opencv2/core.hpp>

#include "analysis/colour_profile.hpp"

namespace analysis {

struct UnmixStats {
  std::int64_t unmixed_px = 0;     // heap pixels lit enough, and near enough the two colours, to unmix
  std::int64_t relabelled_px = 0;  // of which the label changed
};

// Throws core::InputError("--unmix") unless the profile has exactly two species whose first
// colours are two hues (grey levels cannot be unmixed: one is a multiple of the other).
void check_unmixable(const ColourProfile& profile);

// image: the analysed image (BGR); labels: its label image, changed inside `heap`. A pixel
// darker than a fifth of a lit particle (s1 + s2 < 0.2: a gap, a deep shadow) or farther from
// the two colours' plane than a quarter of its own length (a highlight, a third colour) keeps
// its label.
UnmixStats unmix_two_species(const cv::Mat3b& image, cv::Mat1b& labels, const cv::Mat1b& heap, const ColourProfile& profile);

}  // namespace analysis
