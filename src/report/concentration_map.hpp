// Pictures of an analysis: the classification overlay and per-species concentration maps.
#pragma once
#include <opencv2/core.hpp>

#include "analysis/pipeline.hpp"

namespace report {

// The analysed image with every classified pixel painted in its species' reference colour
// (background dark, unclassified magenta), the heap outline in yellow, and the used bins
// outlined. Downscaled (nearest neighbour, colours stay exact; the photo outside the ROI
// sampled the same way) so its long side is at most
// max_side px.
cv::Mat3b classification_overlay(const analysis::AnalysisResult& r, int max_side = 2400);
// With --corners auto: the input image with the box found drawn on it (outline, corners
// numbered in --corners order: 1 bottom-left, 2 bottom-right, 3 top-right, 4 top-left).
cv::Mat3b found_corners_picture(const analysis::AnalysisResult& r);

// Species i's per-bin fraction C_ik as a colour map on the bin grid (viridis, 0..1), used
// bins only, with the grid, axis ticks in mm and a labelled colour bar.
cv::Mat3b concentration_map(const analysis::AnalysisResult& r, std::size_t species);

}  // namespace report
