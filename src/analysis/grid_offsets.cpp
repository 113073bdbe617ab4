#include "analysis/grid_offsets.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "core/error.hpp"

namespace analysis {
namespace {

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

GridOffset no_bins(double dx, double dy, std::size_t n) {
  return {dx, dy, 0, std::vector<double>(n, std::numeric_limits<double>::quiet_NaN())};
}
}  // namespace

FineCells count_fine_cells(const cv::Mat1b& labels, const cv::Mat1b& heap, const BinGrid& grid, std::size_t n_species,
                           int steps, const cv::Mat1w& shares) {
  check_offset_steps(steps);
  // Cells of bin/steps: pixel centre t = (x + 0.5 − ox) / q in cell floor(t); the bin of a grid
  // shifted by i cells is floor((t − i) / steps) = floor((floor(t) − i) / steps), so the
  // shifted bins are exact unions of cells.
  FineCells f;
  f.grid = grid;
  f.steps = steps;
  BinGrid fine = grid;
  fine.bin_px = grid.bin_px / steps;
  f.cells = count_bins(labels, heap, fine, n_species, shares);
  return f;
}

std::vector<BinCounts> shifted_bins(const FineCells& fine, int i, int j, std::size_t n_species) {
  const int steps = fine.steps;
  const double cell_px = fine.grid.bin_px / steps;
  BinGrid shifted = fine.grid;
  shifted.origin_px.x += i * cell_px;
  shifted.origin_px.y -= j * cell_px;
  std::map<std::pair<int, int>, BinCounts> bins;  // (row, col): count_bins' order
  for (const auto& c : fine.cells) {
    const int col = floor_div(c.col - i, steps), row = floor_div(c.row - j, steps);
    auto& b = bins[{row, col}];
    if (b.species_px.empty()) {
      b.col = col, b.row = row;
      b.bin_px = shifted.pixels_in_bin(col, row);
      b.species_px.assign(n_species, 0);
    }
    b.heap_px += c.heap_px;
    b.unclassified_px += c.unclassified_px;
    for (std::size_t s = 0; s < n_species; ++s) b.species_px[s] += c.species_px[s];
  }
  std::vector<BinCounts> counts;
  counts.reserve(bins.size());
  for (auto& [key, b] : bins) counts.push_back(std::move(b));
  return counts;
}

GridOffsets grid_offsets_from_cells(const FineCells& fine, double bin_mm, const std::vector<std::string>& names,
                                    double min_coverage) {
  const int steps = fine.steps;
  std::vector<GridOffset> out;
  for (int j = 0; j < steps; ++j)
    for (int i = 0; i < steps; ++i) {
      const double dx = i * bin_mm / steps, dy = j * bin_mm / steps;
      try {
        const auto st = bin_statistics(shifted_bins(fine, i, j, names.size()), names, min_coverage);
        GridOffset o{dx, dy, st.used.size(), {}};
        for (const auto& s : st.species) o.cov.push_back(s.cov);
        out.push_back(std::move(o));
      } catch (const core::InputError&) {  // no bin qualifies at this shift
        out.push_back(no_bins(dx, dy, names.size()));
      }
    }
  return summarise_offsets(std::move(out), names, steps, bin_mm);
}

GridOffsets image_grid_offsets(const cv::Mat1b& labels, const cv::Mat1b& heap, const BinGrid& grid, double bin_mm,
                               const std::vector<std::string>& names, double min_coverage, int steps) {
  return grid_offsets_from_cells(count_fine_cells(labels, heap, grid, names.size(), steps), bin_mm, names, min_coverage);
}

}  // namespace analysis
