#include "analysis/concentration_stats.hpp"

#include <cmath>
#include <limits>

namespace analysis {

SpeciesStats concentration_stats(const std::vector<double>& c) {
  SpeciesStats s;
  if (c.empty()) return s;
  double sum = 0;
  for (double v : c) sum += v;
  s.mean = sum / static_cast<double>(c.size());
  double ss = 0;
  for (double v : c) ss += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(c.size()));
  // a species in no bin has no CoV: NaN, written as null (0 would read as a perfect mix)
  s.cov = s.mean > 0 ? s.std / s.mean : std::numeric_limits<double>::quiet_NaN();
  return s;
}

}  // namespace analysis
