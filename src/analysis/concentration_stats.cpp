#include "analysis/concentration_stats.hpp"

#include <cmath>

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
  s.cov = s.mean > 0 ? s.std / s.mean : 0.0;
  return s;
}

}  // namespace analysis
