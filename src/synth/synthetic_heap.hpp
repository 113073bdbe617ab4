// Synthetic heap photos: a heap of two species of discs in a box, drawn with the faults of
// real photos (uneven light, shading, sensor noise, JPEG, a frame, perspective), together
// with the exact truth: which species covers each pixel before those faults were added.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "analysis/colour_profile.hpp"

namespace synth {

enum class Segregation { Mixed, Corners, Layered };

struct HeapPhotoSpec {
  double box_w_mm = 191, box_h_mm = 200;  // box interior
  double px_per_mm = 8;
  double frame_mm = 10;                    // wall frame drawn around the interior
  double particle_mm = 1.0;                // mean disc diameter (±10 % spread)
  double peak_x_frac = 0.5;                // peak position across the box
  double peak_h_mm = 110;
  double angle_deg = 34;                   // flank slope
  double blue_fraction = 0.5;              // species B (TAED-blue) number fraction on average
  Segregation segregation = Segregation::Corners;
  double strength = 0.35;                  // amplitude of the segregation field
  double light_gradient = 0.0;             // 0 = even; 0.3 = 30 % darker on one side
  double noise_sigma = 0.0;                // sensor noise, 8-bit units
  double perspective = 0.0;                // corner displacement as a fraction of the size
  unsigned long seed = 1;
  analysis::Rgb colour_a{226, 214, 186};   // BP: beige
  analysis::Rgb colour_b{48, 98, 190};     // TAED: blue
  std::array<std::string, 2> names{"BP", "TAED"};
};

struct HeapPhoto {
  cv::Mat3b image;        // the photo (perspective applied when asked)
  cv::Mat1b truth;        // labels (0, 1, background) of the box interior, fronto-parallel,
                          // one pixel per 1/px_per_mm mm, before light, noise and warp
  double mm_per_px = 0;   // of `truth` (and of `image` when there is no perspective)
  cv::Point2d origin_px;  // box bottom-left in `image` when there is no perspective
  std::vector<cv::Point2d> corners;  // box interior corners in `image`: BL, BR, TR, TL
  double heap_height_mm(double x_mm) const;
  HeapPhotoSpec spec;
};

HeapPhoto make_heap_photo(const HeapPhotoSpec& spec);

// The truth as JSON: the spec, the calibration, and per-bin fractions and CoV at bin_mm
// over the bins the (analytic) heap outline covers to min_coverage.
std::string truth_json(const HeapPhoto& photo, double bin_mm, double min_coverage, const std::string& command);

// A profile matching the generator's colours (for tests and samples).
analysis::ColourProfile profile_for(const HeapPhotoSpec& spec);

}  // namespace synth
