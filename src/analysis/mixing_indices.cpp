#include "analysis/mixing_indices.hpp"

#include <cmath>

namespace analysis {

std::vector<MixingIndices> mixing_indices(const std::vector<SpeciesStats>& species, const std::vector<double>& particles,
                                          const std::optional<Baseline>& baseline) {
  double mean_inverse_n = 0;
  for (double n : particles) mean_inverse_n += 1.0 / n;
  if (!particles.empty()) mean_inverse_n /= double(particles.size());
  std::vector<MixingIndices> out;
  for (std::size_t i = 0; i < species.size(); ++i) {
    const auto& s = species[i];
    MixingIndices m;
    m.name = s.name;
    m.variance = s.std * s.std;
    const double p = s.fraction;
    const double s0 = p * (1.0 - p);
    if (s0 > 0) {
      m.segregated_variance = s0;
      m.danckwerts = m.variance / s0;
    }
    if (!particles.empty() && std::isfinite(mean_inverse_n)) {
      m.random_variance = s0 * mean_inverse_n;
      if (s0 > *m.random_variance) m.lacey = (s0 - m.variance) / (s0 - *m.random_variance);
    }
    if (baseline && i < baseline->species.size() && baseline->species[i].cov > 0 && std::isfinite(s.cov))
      m.cov_over_random = s.cov / baseline->species[i].cov;
    out.push_back(std::move(m));
  }
  return out;
}

const std::vector<IndexDefinition>& mixing_index_definitions() {
  static const std::vector<IndexDefinition> defs = {
      {"lacey", "M = (s0^2 - s^2) / (s0^2 - sR^2); s^2 the bins' variance, s0^2 = P(1-P), sR^2 = P(1-P) mean_k(1/N_k)",
       "P. M. C. Lacey, Developments in the theory of particle mixing, J. Appl. Chem. 4 (1954) 257-268"},
      {"danckwerts", "I = s^2 / s0^2; s0^2 = P(1-P)",
       "P. V. Danckwerts, The definition and measurement of some characteristics of mixtures, Appl. Sci. Res. A3 (1952) 279-296"},
      {"cov_over_random", "CoV / CoV_R; CoV_R the random-mixture baseline's mean CoV on the same bins",
       "the random-mixture comparison of the reference study (its equation 5, Figs. 13-14)"},
  };
  return defs;
}

}  // namespace analysis
