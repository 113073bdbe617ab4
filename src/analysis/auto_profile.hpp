// `--profile auto`: a colour profile found by clustering the region's colours.
#pragma once
#include <opencv2/core.hpp>

#include "analysis/colour_profile.hpp"

namespace analysis {

struct AutoProfileOptions {
  int species = 2;                 // clusters = species + 1 (background)
  unsigned long seed = 1;
  double diameter_mm = 0;          // copied to every species (0 = unknown)
  int max_samples = 60000;         // pixels sampled from the ROI (evenly strided)
};

// k-means in CIELAB (OpenCV, k-means++ seeding from `seed`, 5 attempts). The background is
// the cluster that dominates the top tenth of the ROI (the empty space above a heap), or
// the darkest cluster if none does. Species are named after their colour ("blue",
// "white", ...), ordered by name. The rejection distance is set so 98 % of the sampled
// pixels fall within it of their cluster centre. Two clusters closer than that are one
// colour split in two (a region of fewer colours than asked for): refused, InputError.
ColourProfile auto_profile(const cv::Mat3b& bgr, const cv::Mat1b& roi, const AutoProfileOptions& options);

// A plain colour name for a CIELAB colour ("white", "beige", "blue", "green", ...).
std::string colour_name(const cv::Vec3f& lab);

}  // namespace analysis
