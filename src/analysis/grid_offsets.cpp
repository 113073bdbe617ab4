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

GridOffsets image_grid_offsets(const cv::Mat1b& labels, const cv::Mat1b& heap, const BinGrid& grid, double bin_mm,
                               const std::vector<std::string>& names, double min_coverage, int steps) {
  check_offset_steps(steps);
  // Cells of bin/steps: pixel centre t = (x + 0.5 − ox) / q in cell floor(t); the bin of a grid
  // shifted by i cells is floor((t − i) / steps) = floor((floor(t) − i) / steps), so the
  // shifted bins are exact unions of cells.
  BinGrid fine = grid;
  fine.bin_px = grid.bin_px / steps;
  const auto cells = count_bins(labels, heap, fine, names.size());
  std::vector<GridOffset> out;
  for (int j = 0; j < steps; ++j)
    for (int i = 0; i < steps; ++i) {
      BinGrid shifted = grid;
      shifted.origin_px.x += i * fine.bin_px;
      shifted.origin_px.y -= j * fine.bin_px;
      std::map<std::pair<int, int>, BinCounts> bins;  // (row, col)
      for (const auto& c : cells) {
        const int col = floor_div(c.col - i, steps), row = floor_div(c.row - j, steps);
        auto& b = bins[{row, col}];
        if (b.species_px.empty()) {
          b.col = col, b.row = row;
          b.bin_px = shifted.pixels_in_bin(col, row);
          b.species_px.assign(names.size(), 0);
        }
        b.heap_px += c.heap_px;
        b.unclassified_px += c.unclassified_px;
        for (std::size_t s = 0; s < names.size(); ++s) b.species_px[s] += c.species_px[s];
      }
      std::vector<BinCounts> counts;
      for (auto& [key, b] : bins) counts.push_back(std::move(b));
      const double dx = i * bin_mm / steps, dy = j * bin_mm / steps;
      try {
        const auto st = bin_statistics(counts, names, min_coverage);
        GridOffset o{dx, dy, st.used.size(), {}};
        for (const auto& s : st.species) o.cov.push_back(s.cov);
        out.push_back(std::move(o));
      } catch (const core::InputError&) {  // no bin qualifies at this shift
        out.push_back(no_bins(dx, dy, names.size()));
      }
    }
  return summarise_offsets(std::move(out), names, steps, bin_mm);
}

}  // namespace analysis
