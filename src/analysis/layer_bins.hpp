// The paper's "particle number" method: bodies counted in 3-D bins of a thin layer of the
// heap (a slab parallel to the front wall), C_ik as particle-number fractions, μ, σ, CoV and
// the random-mixture baseline with each bin's own particle count.
//
// Rules (the same as for image bins, in volume):
// - a body belongs to the layer and to the bin holding its centre of mass;
// - bins are squares of bin_mm in x (from the box's left wall) and z (from the floor), the
//   layer's full depth in y;
// - a bin is used when the heap fills at least min_coverage of its volume and it holds a
//   body. The heap is taken as solid below the layer's free surface h(x) (free_surface
//   below, of the layer's bodies; the floor where there are none). Coverage is then
//   ∫ clamp(h(x) − z_bin, 0, bin) dx / bin² over the bin's width. Bins under the surface
//   near the peak or a flank are the ones that fall short.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/concentration_stats.hpp"
#include "analysis/offset_spread.hpp"
#include "analysis/random_mixture.hpp"

namespace analysis {

struct CountedBody {
  double x = 0, y = 0, z = 0;  // centre of mass, m, box frame
  double radius = 0;           // of its volume-equivalent sphere, m
  std::uint32_t species = 0;
};

struct LayerSpec {
  std::string name;
  double from_mm = 0, to_mm = 0;  // depth from the front wall (y), mm
};
// "NAME:FROM_MM:TO_MM"; core::InputError("--layer") when malformed.
LayerSpec parse_layer(const std::string& text);

struct LayerBin {
  int col = 0, row = 0;
  double coverage = 0;
  std::vector<std::int64_t> counts;  // (n_species)
  std::int64_t total() const {
    std::int64_t n = 0;
    for (auto c : counts) n += c;
    return n;
  }
};

struct LayerOptions {
  double bin_mm = 10;
  double min_coverage = 0.9;
  double box_x_min = 0, box_x_max = 0;  // m; bins anchored at box_x_min
  double front_y = 0;                   // m; the front wall, where layer depths start
  double floor_z = 0;                   // m
  // the grid shifted right (x) and up (z) by these, mm, each in [0, bin_mm): bins then start
  // at box_x_min + dx and floor_z + dz, and the parts of a bin outside the box count as empty
  std::array<double, 2> grid_offset_mm{0.0, 0.0};
  BaselineOptions baseline;
  bool draw_baseline = true;            // false: r.baseline stays empty (the grid-offset sweep)
  int grid_offset_steps = 0;            // 1-16: also the CoV over steps x steps shifted grids (0: not)
};

struct LayerResult {
  LayerSpec layer;
  LayerOptions options;
  std::vector<std::string> names;
  std::int64_t bodies_in_layer = 0;
  std::vector<LayerBin> bins;                 // every bin holding a body of the layer, row then column
  std::vector<std::size_t> used;              // indices into bins
  std::vector<std::vector<double>> fraction;  // (n_species x used) C_ik
  std::vector<SpeciesStats> species;
  std::vector<double> particles;              // N_k per used bin
  Baseline baseline;
  std::vector<double> surface_mm;             // h(x) per column, mm above the floor
  double column_mm = 0;
  std::optional<GridOffsets> grid_offsets;  // when options.grid_offset_steps > 0
};

// A heap's free surface from its bodies: the highest body top (z + r) in columns one mean
// body diameter wide from x_min, the largest of each column and its two neighbours (so a
// missing top body does not cut a notch); -inf where neither a column nor its neighbours
// hold a body. A body counts only when the floor or another body within 1.5 diameters
// below it (same or next column) holds it up, so one still in flight makes no spike.
// Shared by the layer coverage and the bodies' angle of repose.
struct FreeSurface {
  double column = 0;        // column width, m
  std::vector<double> top;  // per column, m
};
FreeSurface free_surface(const std::vector<const CountedBody*>& bodies, double x_min, double x_max);

// Throws core::InputError("--layer") for an empty layer, ("--min-coverage") when no bin
// qualifies.
LayerResult layer_bins(const std::vector<CountedBody>& bodies, const std::vector<std::string>& names,
                       const LayerSpec& layer, const LayerOptions& options);

}  // namespace analysis
