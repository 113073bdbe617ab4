// Square bins of bin_mm anchored at the box's bottom-left corner, and per-bin pixel counts.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "analysis/concentration_stats.hpp"

namespace analysis {

// Bin (col, row): col counts right from the box's left wall, row up from its floor.
// A pixel belongs to the bin holding its centre.
struct BinGrid {
  double bin_px = 0;     // bin side in pixels (bin_mm / mm_per_px; need not be whole)
  cv::Point2d origin_px; // box bottom-left corner in image pixels
  int col_of(int x) const;
  int row_of(int y) const;
  // pixel centres the whole bin holds, inside the image or not (for the coverage ratio)
  std::int64_t pixels_in_bin(int col, int row) const;
  cv::Rect2d rect_px(int col, int row) const;  // in image pixel coordinates
};

struct BinCounts {
  int col = 0, row = 0;
  std::int64_t bin_px = 0;       // pixel centres in the whole square
  std::int64_t heap_px = 0;      // of those, inside the heap mask
  // (n_species) species pixels inside the heap mask; a pixel split by its colour shares
  // (analyse --unmix shares) counts its share to each of the two
  std::vector<double> species_px;
  std::int64_t unclassified_px = 0;      // inside the heap mask
  double coverage() const { return bin_px ? double(heap_px) / double(bin_px) : 0.0; }
};

// One pass over the image: every bin the heap touches, ordered by row then column. shares
// (optional, two species): each pixel's share of species 0 (colour_unmix.hpp), or kNoShare
// where it counts whole to its label. The counts are summed in fixed point (1/kShareOne of a
// pixel), so they do not depend on the thread count.
std::vector<BinCounts> count_bins(const cv::Mat1b& labels, const cv::Mat1b& heap, const BinGrid& grid,
                                  std::size_t n_species, const cv::Mat1w& shares = cv::Mat1w());

struct BinStatistics {
  double min_coverage = 0;
  std::vector<std::size_t> used;            // indices into the counts of the bins used
  std::vector<std::vector<double>> fraction;  // (n_species x used.size()) C_ik
  std::vector<SpeciesStats> species;        // (n_species)
};

// Bins with coverage >= min_coverage and at least one species pixel; C_ik pixel fractions.
// Throws core::InputError("--min-coverage", ...) when no bin qualifies.
BinStatistics bin_statistics(const std::vector<BinCounts>& counts, const std::vector<std::string>& names,
                             double min_coverage);

}  // namespace analysis
