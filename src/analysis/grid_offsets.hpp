// Grid-offset CoV spread for image bins (see offset_spread.hpp for what is computed).
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "analysis/offset_spread.hpp"
#include "analysis/square_bins.hpp"

namespace analysis {

// The counts at 1/steps of a bin (count_bins on that finer grid): every grid shifted by a
// whole number of those cells is a union of them.
struct FineCells {
  BinGrid grid;  // the unshifted grid
  int steps = 1;
  std::vector<BinCounts> cells;
};
// shares: as for count_bins
FineCells count_fine_cells(const cv::Mat1b& labels, const cv::Mat1b& heap, const BinGrid& grid, std::size_t n_species,
                           int steps, const cv::Mat1w& shares = cv::Mat1w());
// The bins of the grid shifted right by i cells and up by j (0 <= i, j < steps), summed from
// the cells: the same counts as count_bins on that grid (a pixel is in the bin holding its
// centre), in the same order.
std::vector<BinCounts> shifted_bins(const FineCells& fine, int i, int j, std::size_t n_species);

// The CoV over each of the steps x steps shifted grids.
GridOffsets grid_offsets_from_cells(const FineCells& fine, double bin_mm, const std::vector<std::string>& names,
                                    double min_coverage);
// One pass over the image at 1/steps of a bin, then each shifted grid summed from those cells.
GridOffsets image_grid_offsets(const cv::Mat1b& labels, const cv::Mat1b& heap, const BinGrid& grid, double bin_mm,
                               const std::vector<std::string>& names, double min_coverage, int steps);

}  // namespace analysis
