// The paper's equations 1-4: mean, standard deviation (1/n) and CoV of per-bin fractions.
// Shared by image bins (pixels) and 3-D bins (particles).
#pragma once
#include <string>
#include <vector>

namespace analysis {

struct SpeciesStats {
  std::string name;
  double fraction = 0;  // overall fraction of this species in the used bins
  double mean = 0;      // μ_i = mean_k C_ik
  double std = 0;       // σ_i = sqrt(mean_k (C_ik − μ_i)²)
  double cov = 0;       // σ_i / μ_i (0 when μ_i = 0)
};

// fractions: C_ik for one species over the used bins.
SpeciesStats concentration_stats(const std::vector<double>& fractions);

}  // namespace analysis
