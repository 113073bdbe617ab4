#include "analysis/square_bins.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <stdexcept>

#include "analysis/colour_unmix.hpp"
#include "analysis/labels.hpp"
#include "core/error.hpp"

namespace analysis {

int BinGrid::col_of(int x) const { return static_cast<int>(std::floor((x + 0.5 - origin_px.x) / bin_px)); }
int BinGrid::row_of(int y) const { return static_cast<int>(std::floor((origin_px.y - (y + 0.5)) / bin_px)); }

std::int64_t BinGrid::pixels_in_bin(int col, int row) const {
  const auto nx = static_cast<std::int64_t>(std::ceil(origin_px.x + (col + 1) * bin_px - 0.5) -
                                            std::ceil(origin_px.x + col * bin_px - 0.5));
  const auto ny = static_cast<std::int64_t>(std::floor(origin_px.y - 0.5 - row * bin_px) -
                                            std::floor(origin_px.y - 0.5 - (row + 1) * bin_px));
  return nx * ny;
}

cv::Rect2d BinGrid::rect_px(int col, int row) const {
  return {origin_px.x + col * bin_px, origin_px.y - (row + 1) * bin_px, bin_px, bin_px};
}

std::vector<BinCounts> count_bins(const cv::Mat1b& labels, const cv::Mat1b& heap, const BinGrid& grid,
                                  std::size_t n_species, const cv::Mat1w& shares) {
  if (!(grid.bin_px > 0)) throw core::InputError("--bin-mm", "bin size must be > 0");
  if (!shares.empty() && (shares.size() != labels.size() || n_species != 2))
    throw std::logic_error("count_bins: a share image needs two species and the labels' size");
  // species counters in units of 1/kShareOne of a pixel when shares split pixels
  const std::int64_t one = shares.empty() ? 1 : kShareOne;
  std::vector<int> col(labels.cols), row(labels.rows);
  for (int x = 0; x < labels.cols; ++x) col[x] = grid.col_of(x);
  for (int y = 0; y < labels.rows; ++y) row[y] = grid.row_of(y);
  const int c0 = *std::min_element(col.begin(), col.end()), c1 = *std::max_element(col.begin(), col.end());
  const int r0 = *std::min_element(row.begin(), row.end()), r1 = *std::max_element(row.begin(), row.end());
  const std::size_t ncols = c1 - c0 + 1, nrows = r1 - r0 + 1;
  // per bin: heap pixels, unclassified pixels, then one counter per species
  const std::size_t stride = n_species + 2;
  const std::size_t cells = ncols * nrows * stride;
  std::vector<std::int64_t> total(cells, 0);
  // the pixels of a row fall into runs of one bin column each (col_of rises with x)
  struct Run {
    int begin, end;
    std::size_t offset;  // of its cell from the row's first
  };
  std::vector<Run> runs;
  for (int x = 0; x < labels.cols; ++x)
    if (runs.empty() || col[x] != col[x - 1]) runs.push_back({x, x + 1, static_cast<std::size_t>(col[x] - c0) * stride});
    else runs.back().end = x + 1;
  // two species, whole pixels (the usual case): each run counted in registers, vectorised
  const bool by_runs = n_species == 2 && shares.empty();
#pragma omp parallel
  {
    std::vector<std::int64_t> local(cells, 0);
#pragma omp for schedule(static)
    for (int y = 0; y < labels.rows; ++y) {
      const auto* l = labels.ptr<std::uint8_t>(y);
      const auto* h = heap.ptr<std::uint8_t>(y);
      const std::uint16_t* sh = shares.empty() ? nullptr : shares.ptr<std::uint16_t>(y);
      std::int64_t* rowbase = local.data() + static_cast<std::size_t>(row[y] - r0) * ncols * stride;
      if (by_runs) {
        for (const Run& run : runs) {
          int in_heap = 0, unclassified = 0, first = 0, second = 0;
          for (int x = run.begin; x < run.end; ++x) {
            const int m = h[x] != 0;
            const std::uint8_t lab = l[x];
            in_heap += m;
            first += m & (lab == 0);
            second += m & (lab == 1);
            unclassified += m & (lab == kUnclassified);
          }
          std::int64_t* cell = rowbase + run.offset;
          cell[0] += in_heap, cell[1] += unclassified, cell[2] += first, cell[3] += second;
        }
        continue;
      }
      for (int x = 0; x < labels.cols; ++x) {
        if (!h[x]) continue;
        std::int64_t* cell = rowbase + static_cast<std::size_t>(col[x] - c0) * stride;
        ++cell[0];
        if (sh && sh[x] != kNoShare) {
          cell[2] += sh[x];
          cell[3] += kShareOne - sh[x];
          continue;
        }
        const std::uint8_t lab = l[x];
        if (lab < n_species) cell[2 + lab] += one;
        else if (lab == kUnclassified) ++cell[1];
      }
    }
#pragma omp critical
    for (std::size_t i = 0; i < cells; ++i) total[i] += local[i];
  }
  std::vector<BinCounts> out;
  for (std::size_t r = 0; r < nrows; ++r)
    for (std::size_t c = 0; c < ncols; ++c) {
      const std::int64_t* cell = total.data() + (r * ncols + c) * stride;
      if (cell[0] == 0) continue;
      BinCounts b;
      b.col = static_cast<int>(c) + c0;
      b.row = static_cast<int>(r) + r0;
      b.bin_px = grid.pixels_in_bin(b.col, b.row);
      b.heap_px = cell[0];
      b.unclassified_px = cell[1];
      for (std::size_t i = 0; i < n_species; ++i) b.species_px.push_back(double(cell[2 + i]) / double(one));
      out.push_back(std::move(b));
    }
  return out;
}

BinStatistics bin_statistics(const std::vector<BinCounts>& counts, const std::vector<std::string>& names,
                             double min_coverage) {
  if (!(min_coverage > 0 && min_coverage <= 1)) throw core::InputError("--min-coverage", "must be in (0, 1]");
  BinStatistics st;
  st.min_coverage = min_coverage;
  const std::size_t n = names.size();
  st.fraction.assign(n, {});
  std::vector<double> species_total(n, 0.0);
  double all_total = 0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const auto& b = counts[k];
    double sum = 0;
    for (auto v : b.species_px) sum += v;
    if (b.coverage() + 1e-12 < min_coverage || sum == 0) continue;
    st.used.push_back(k);
    for (std::size_t i = 0; i < n; ++i) {
      st.fraction[i].push_back(b.species_px[i] / sum);
      species_total[i] += b.species_px[i];
    }
    all_total += sum;
  }
  if (st.used.empty())
    throw core::InputError("--min-coverage", "no bin is covered by the heap to " + std::to_string(min_coverage) +
                                                 " (smaller --bin-mm or --min-coverage, or check the calibration)");
  for (std::size_t i = 0; i < n; ++i) {
    st.species.push_back(concentration_stats(st.fraction[i]));
    st.species.back().name = names[i];
    st.species.back().fraction = species_total[i] / all_total;
  }
  return st;
}

}  // namespace analysis
