// Grid-offset CoV spread for image bins (see offset_spread.hpp for what is computed).
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "analysis/offset_spread.hpp"
#include "analysis/square_bins.hpp"

namespace analysis {

// One pass over the image at 1/steps of a bin, then each shifted grid summed from those
// cells (a pixel is in the shifted bin holding its centre, exactly as count_bins).
GridOffsets image_grid_offsets(const cv::Mat1b& labels, const cv::Mat1b& heap, const BinGrid& grid, double bin_mm,
                               const std::vector<std::string>& names, double min_coverage, int steps);

}  // namespace analysis
