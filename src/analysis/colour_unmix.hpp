// Boundary pixels split by their colour shares (`analyse --unmix`), for two species.
//
// Pixel classification alone loses the rims of particles where the two species touch (blur
// and shading there give colours near neither reference) but keeps them where a species
// touches itself, so a species loses most where it is the minority and every bin's deviation
// from the mean reads larger than it is: a photo-style render analysed through its corners
// read a per-bin gain of 1.17-1.30 (bench/photo_bias.sh). Unmixing models a pixel as
// v = s1 A + s2 B, A and B the species' lit colours (their first profile colours), and solves
// for the shares by least squares. The shares do not depend on the shading (a shaded particle
// scales both).
//
// Two ways to use them:
// - labels: the pixel goes to the species with the larger share; for a symmetric blur the
//   half-and-half point is the true edge. A sliver of one species between two particles of
//   the other, which the blur and JPEG's half-resolution colour leave nowhere at half, is
//   still lost.
// - shares: the pixel counts to each species by its share, s1 / (s1 + s2), in every bin. A
//   blur, a resampling and JPEG's colour subsampling are weighted sums of neighbouring pixels,
//   so they move colour between pixels without changing how much of each there is: the shares
//   of a bin keep each species' area, slivers included (linear spectral unmixing; Keshava &
//   Mustard, IEEE Signal Processing Magazine 19 (2002) 44). Here the backing is taken off
//   first, v - K = s1 (A - K) + s2 (B - K) with K the profile's first background colour, so
//   that a particle's edge blurred into the backing counts to that particle alone; which
//   pixels are particle and which backing stays the classification's (a pixel given to the
//   background keeps no share). A transparent particle mixes its colour with what lies
//   behind it, and counts partly to that.
#pragma once
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "analysis/colour_profile.hpp"

namespace analysis {

enum class UnmixMode { Off, Labels, Shares };
// "labels", "shares"; throws core::InputError(where) for anything else
UnmixMode unmix_mode_from(const std::string& text, const std::string& where);
const char* to_string(UnmixMode mode);

// A pixel's share of species 0 in the share image: 0..kShareOne, or kNoShare where the pixel
// counts whole to its label.
constexpr std::uint16_t kShareOne = 1 << 14;
constexpr std::uint16_t kNoShare = 0xFFFF;

struct UnmixStats {
  UnmixMode mode = UnmixMode::Labels;
  std::int64_t unmixed_px = 0;     // heap pixels lit enough, and near enough the two colours, to unmix
  std::int64_t relabelled_px = 0;  // of which the label changed
  std::int64_t shared_px = 0;      // shares: of the heap's pixels, those counted by their shares
};

// Least-squares shares of a colour v in the plane of two colours a and b (v = s1 a + s2 b),
// or none when v is too dark to read (s1 + s2 < 0.2: a gap, a deep shadow) or farther from
// that plane than a quarter of its own length (a highlight, a third colour).
class TwoColours {
 public:
  TwoColours(const cv::Vec3d& a, const cv::Vec3d& b);
  // the profile's two species' lit colours (their first), as BGR
  static TwoColours lit(const ColourProfile& profile);
  bool solve(const cv::Vec3d& v, double& s1, double& s2) const;

  static constexpr double kMinShare = 0.2;
  static constexpr double kMaxOffPlane = 0.25;

 private:
  cv::Vec3d a_, b_;
  double aa_, bb_, ab_, det_;
};

// Throws core::InputError("--unmix") unless the profile has exactly two species whose first
// colours are two hues (grey levels cannot be unmixed: one is a multiple of the other).
void check_unmixable(const ColourProfile& profile);

// image: the analysed image (BGR); labels: its label image, changed inside `heap`. A pixel
// darker than a fifth of a lit particle (s1 + s2 < 0.2: a gap, a deep shadow) or farther from
// the two colours' plane than a quarter of its own length (a highlight, a third colour) keeps
// its label. With `shares` (UnmixMode::Shares), it is also given the image's size and every
// heap pixel's share of species 0 by the backing-relative model above (kNoShare for those
// that keep their label: labelled background, or failing the same two tests); labels are set
// as for UnmixMode::Labels.
UnmixStats unmix_two_species(const cv::Mat3b& image, cv::Mat1b& labels, const cv::Mat1b& heap, const ColourProfile& profile,
                             cv::Mat1w* shares = nullptr);

}  // namespace analysis
