#include "analysis/layer_bins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/text.hpp"

namespace analysis {

LayerSpec parse_layer(const std::string& text) {
  const auto c1 = text.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  if (c1 == 0 || c2 == std::string::npos)
    throw core::InputError("--layer", "expected NAME:FROM_MM:TO_MM (depth from the front wall), got '" + text + "'");
  LayerSpec s;
  s.name = text.substr(0, c1);
  const auto v = core::parse_doubles(text.substr(c1 + 1, c2 - c1 - 1) + "," + text.substr(c2 + 1), "--layer " + text, 2);
  s.from_mm = v[0];
  s.to_mm = v[1];
  if (!(s.from_mm >= 0 && s.to_mm > s.from_mm))
    throw core::InputError("--layer", "'" + text + "': need 0 <= FROM_MM < TO_MM");
  return s;
}

FreeSurface free_surface(const std::vector<const CountedBody*>& bodies, double x_min, double x_max) {
  FreeSurface s;
  if (bodies.empty()) return s;
  double floor = std::numeric_limits<double>::infinity();
  for (const auto* p : bodies) s.column += 2 * p->radius, floor = std::min(floor, p->z - p->radius);
  s.column /= double(bodies.size());
  const int n = std::max(1, static_cast<int>(std::ceil((x_max - x_min) / s.column)));
  std::vector<std::vector<double>> tops(n);  // body tops per column, highest first
  for (const auto* p : bodies) tops[std::clamp(static_cast<int>((p->x - x_min) / s.column), 0, n - 1)].push_back(p->z + p->radius);
  for (auto& c : tops) std::sort(c.begin(), c.end(), std::greater<>());
  // A top counts when something holds it up: the floor, or another body's top in its column
  // or the next within 1.5 diameters below it. Bodies still in flight (a late bounce when
  // the run is called settled) are passed over instead of raising a spike.
  const double reach = 1.5 * s.column;
  auto supported = [&](int c, std::size_t k) {
    const double t = tops[c][k];
    if (t - floor <= reach) return true;
    for (int d = std::max(c - 1, 0); d <= std::min(c + 1, n - 1); ++d)
      for (std::size_t j = 0; j < tops[d].size(); ++j)
        if ((d != c || j != k) && tops[d][j] < t + 1e-12 && tops[d][j] >= t - reach) return true;
    return false;
  };
  std::vector<double> top(n, -std::numeric_limits<double>::infinity());
  for (int c = 0; c < n; ++c)
    for (std::size_t k = 0; k < tops[c].size(); ++k)
      if (supported(c, k)) {
        top[c] = tops[c][k];
        break;
      }
  s.top.resize(n);
  for (int c = 0; c < n; ++c) s.top[c] = std::max({top[c], top[std::max(c - 1, 0)], top[std::min(c + 1, n - 1)]});
  return s;
}

namespace {
// the layer's CoV on each shifted grid (no baseline drawn for them)
GridOffsets layer_grid_offsets(const std::vector<CountedBody>& bodies, const std::vector<std::string>& names,
                               const LayerSpec& layer, const LayerOptions& options, int steps) {
  std::vector<GridOffset> out;
  for (int j = 0; j < steps; ++j)
    for (int i = 0; i < steps; ++i) {
      LayerOptions o = options;
      o.grid_offset_mm = {i * options.bin_mm / steps, j * options.bin_mm / steps};
      o.draw_baseline = false;
      o.grid_offset_steps = 0;
      try {
        const auto r = layer_bins(bodies, names, layer, o);
        GridOffset g{o.grid_offset_mm[0], o.grid_offset_mm[1], r.used.size(), {}};
        for (const auto& s : r.species) g.cov.push_back(s.cov);
        out.push_back(std::move(g));
      } catch (const core::InputError&) {
        out.push_back({o.grid_offset_mm[0], o.grid_offset_mm[1], 0, std::vector<double>(names.size(), std::numeric_limits<double>::quiet_NaN())});
      }
    }
  return summarise_offsets(std::move(out), names, steps, options.bin_mm);
}

}  // namespace

LayerResult layer_bins(const std::vector<CountedBody>& bodies, const std::vector<std::string>& names,
                       const LayerSpec& layer, const LayerOptions& o) {
  if (!(o.bin_mm > 0)) throw core::InputError("--bin-mm", "must be > 0");
  if (!(o.min_coverage >= 0 && o.min_coverage <= 1)) throw core::InputError("--min-coverage", "must be in [0, 1]");
  for (double d : o.grid_offset_mm)
    if (!(d >= 0 && d < o.bin_mm)) throw core::InputError("--grid-offsets", "a grid offset must be in [0, bin_mm)");
  if (o.grid_offset_steps != 0) check_offset_steps(o.grid_offset_steps);
  LayerResult r;
  r.layer = layer;
  r.options = o;
  r.names = names;
  const double y0 = o.front_y + layer.from_mm / 1000, y1 = o.front_y + layer.to_mm / 1000, b = o.bin_mm / 1000;
  std::vector<const CountedBody*> in;
  for (const auto& p : bodies)
    if (p.y >= y0 && p.y < y1 && p.x >= o.box_x_min && p.x < o.box_x_max) in.push_back(&p);
  r.bodies_in_layer = static_cast<std::int64_t>(in.size());
  if (in.empty()) {
    std::ostringstream m;
    m << "layer '" << layer.name << "' (" << layer.from_mm << " to " << layer.to_mm << " mm from the front wall) holds no body";
    throw core::InputError("--layer", m.str());
  }
  // the layer's free surface, column by column (the floor where no body stands)
  const FreeSurface surface = free_surface(in, o.box_x_min, o.box_x_max);
  const double col = surface.column;
  const int n_cols = static_cast<int>(surface.top.size());
  std::vector<double> h(n_cols);
  for (int c = 0; c < n_cols; ++c) h[c] = std::max(o.floor_z, surface.top[c]);
  r.column_mm = col * 1000;
  for (double v : h) r.surface_mm.push_back((v - o.floor_z) * 1000);
  // coverage of a bin: area under h(x) within the bin's square, integrated column piece by piece
  // (a shifted grid's bins may reach past a wall or below the floor: that part holds no heap)
  const double gx = o.box_x_min + o.grid_offset_mm[0] / 1000, gz = o.floor_z + o.grid_offset_mm[1] / 1000;
  auto coverage = [&](int bc, int br) {
    const double x0 = gx + bc * b, z0 = gz + br * b;
    const double xa = std::max(x0, o.box_x_min), xb = std::min(x0 + b, o.box_x_max);
    const double za = std::max(z0, o.floor_z), zb = z0 + b;
    double area = 0;
    for (int c = std::max(0, int((xa - o.box_x_min) / col)); c < n_cols; ++c) {
      const double ca = o.box_x_min + c * col, cb = ca + col;
      if (ca >= xb) break;
      const double w = std::min(cb, xb) - std::max(ca, xa);
      if (w > 0) area += w * std::max(0.0, std::min(h[c], zb) - za);
    }
    return area / (b * b);
  };
  std::map<std::pair<int, int>, LayerBin> by_bin;  // (row, col) -> bin, ordered row then column
  for (const auto* p : in) {
    const int bc = static_cast<int>(std::floor((p->x - gx) / b));
    const int br = static_cast<int>(std::floor((p->z - gz) / b));
    auto& bin = by_bin[{br, bc}];
    if (bin.counts.empty()) {
      bin.col = bc, bin.row = br;
      bin.counts.assign(names.size(), 0);
    }
    if (p->species < names.size()) ++bin.counts[p->species];
  }
  for (auto& [key, bin] : by_bin) {
    bin.coverage = coverage(bin.col, bin.row);
    r.bins.push_back(bin);
  }
  for (std::size_t k = 0; k < r.bins.size(); ++k)
    if (r.bins[k].coverage >= o.min_coverage && r.bins[k].total() > 0) r.used.push_back(k);
  if (r.used.empty()) {
    std::ostringstream m;
    m << "no " << o.bin_mm << " mm bin of layer '" << layer.name << "' is filled to " << o.min_coverage
      << " (smaller --bin-mm or --min-coverage)";
    throw core::InputError("--min-coverage", m.str());
  }
  r.fraction.assign(names.size(), {});
  std::vector<double> overall(names.size(), 0.0);
  double all = 0;
  for (std::size_t k : r.used) {
    const auto& bin = r.bins[k];
    const double n = double(bin.total());
    r.particles.push_back(n);
    for (std::size_t i = 0; i < names.size(); ++i) {
      r.fraction[i].push_back(bin.counts[i] / n);
      overall[i] += bin.counts[i];
    }
    all += n;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto s = concentration_stats(r.fraction[i]);
    s.name = names[i];
    s.fraction = overall[i] / all;
    overall[i] = s.fraction;
    r.species.push_back(s);
  }
  if (o.draw_baseline) r.baseline = random_mixture_baseline(r.particles, overall, names, o.baseline);
  if (o.grid_offset_steps > 0) r.grid_offsets = layer_grid_offsets(bodies, names, layer, o, o.grid_offset_steps);
  return r;
}

}  // namespace analysis
