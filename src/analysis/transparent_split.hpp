// A see-through species (`analyse --transparent NAME`), for two species of two hues.
//
// A transparent particle lets part of what lies behind it through: its pixels mix its own
// colour with the bed's. Among particles of the other species such a pixel unmixes as half
// of each or less, so the larger-share rule of `--unmix` gives it to the opaque species and
// the transparent one is lost where it is the minority: on the photo-style test heap with
// TAED at opacity 0.3, TAED's CoV read 33 % high. An opaque particle shows none of the
// transparent species' colour, though, and a transparent one shows its own colour at every
// pixel. So each heap pixel's share of the transparent species' colour, f = s_T / (s_T + s_O)
// (colour_unmix.hpp's least squares), is taken over the heap: the opaque species' pixels
// pile up near 0, the transparent species' lie higher, wherever their bed puts them, and
// the edges between the two species fill the range between. The pixels are split at the
// histogram's first clear valley above the opaque species' pile: the histogram is smoothed
// by a running mean of three, as in Prewitt & Mendelsohn's minimum method (Ann. N. Y. Acad.
// Sci. 128 (1966) 1035; ImageJ's "Minimum" auto-threshold), until the first low point after
// its first maximum is at most half as high as the lower of the maxima either side of it.
// (The minimum method itself smooths to two maxima and can join the opaque pile to the see-
// through pixels of a species among the other, and split off those among their own kind.)
// At or above it a pixel is the transparent species (and, with `--unmix shares`, counts to
// it whole); below it, the other species (with `--unmix shares`, by the share it has).
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "analysis/colour_profile.hpp"

namespace analysis {

struct TransparentOption {
  std::string species;
  std::optional<double> share;  // the split given by hand (0 < share < 1); none: the valley
  // "NAME" or "NAME=SHARE"; throws core::InputError("--transparent")
  static TransparentOption parse(const std::string& text);
};

struct TransparentSplit {
  std::string species;
  std::size_t index = 0;      // in the profile
  double threshold = 0;       // a pixel whose share of the species' colour is at least this is the species
  bool given = false;         // by hand (TransparentOption::share), else the valley
  std::string method;         // how the threshold was found
  int smoothings = 0;         // the valley: running means taken until it was clear (histogram_valley)
  std::int64_t split_px = 0, relabelled_px = 0;  // heap pixels unmixed; of which given another label
};

// The bin (0..255) of the first clear valley of a 256-bin histogram: from its first maximum
// (the ends padded with zeros, so that a pile-up in the first bin is one), the lowest point
// before it rises again, once that is at most half as high as the lower of the maxima either
// side of it, the histogram smoothed by a running mean of three until it is; nullopt if the
// histogram never rises again (one group), or after 10,000 smoothings. *smoothings gets how
// many were taken.
std::optional<int> histogram_valley(const double (&histogram)[256], int* smoothings);

// Throws core::InputError("--transparent") unless the profile has two species of two hues and
// one of them is option.species.
void check_transparent(const ColourProfile& profile, const TransparentOption& option);

// image, labels, heap as for unmix_two_species (which runs first); with `shares` (the share
// image of `--unmix shares`), the pixels given to the transparent species count to it whole.
// Throws core::InputError("--transparent") when the valley is not found (the heap's shares
// show one group), with how to give the split by hand.
TransparentSplit split_transparent(const cv::Mat3b& image, cv::Mat1b& labels, const cv::Mat1b& heap,
                                   const ColourProfile& profile, const TransparentOption& option, cv::Mat1w* shares);

}  // namespace analysis
