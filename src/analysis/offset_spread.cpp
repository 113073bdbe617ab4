#include "analysis/offset_spread.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace analysis {

void check_offset_steps(int steps) {
  if (steps < 1 || steps > 16) throw core::InputError("--grid-offsets", "must be a whole number from 1 to 16");
}

GridOffsets summarise_offsets(std::vector<GridOffset> offsets, const std::vector<std::string>& names, int steps, double bin_mm) {
  GridOffsets g;
  g.steps = steps;
  g.step_mm = bin_mm / steps;
  g.offsets = std::move(offsets);
  auto counts = [](const GridOffset& o, std::size_t i) { return o.bins_used >= 2 && i < o.cov.size() && std::isfinite(o.cov[i]); };
  g.bins_min = g.offsets.empty() ? 0 : g.offsets[0].bins_used;
  for (const auto& o : g.offsets) g.bins_min = std::min(g.bins_min, o.bins_used), g.bins_max = std::max(g.bins_max, o.bins_used);
  for (std::size_t i = 0; i < names.size(); ++i) {
    OffsetSpread s;
    s.name = names[i];
    double sum = 0, ss = 0;
    s.min = std::numeric_limits<double>::infinity(), s.max = -s.min;
    for (const auto& o : g.offsets)
      if (counts(o, i)) {
        ++s.offsets;
        sum += o.cov[i];
        s.min = std::min(s.min, o.cov[i]);
        s.max = std::max(s.max, o.cov[i]);
      }
    if (s.offsets == 0) {
      s.mean = s.min = s.max = s.sd = std::numeric_limits<double>::quiet_NaN();
    } else {
      s.mean = sum / double(s.offsets);
      for (const auto& o : g.offsets)
        if (counts(o, i)) ss += (o.cov[i] - s.mean) * (o.cov[i] - s.mean);
      s.sd = std::sqrt(ss / double(s.offsets));
    }
    g.species.push_back(s);
  }
  return g;
}


}  // namespace analysis
