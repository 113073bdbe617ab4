// Mixing indices beside the CoV, per species, from the same bins (DESIGN.md "Analysis
// definitions"; formulas and sources in the README):
//   σ²   = the variance of the bins' fractions about their mean (1/n, as the CoV's σ);
//   σ₀²  = P (1 − P), the variance of a fully segregated mixture, P the species' overall fraction;
//   σ_R² = P (1 − P) · mean_k(1 / N_k), the variance a random mixture shows on bins of N_k
//          particles (the expectation the random-mixture baseline samples);
//   Lacey (1954)       M = (σ₀² − σ²) / (σ₀² − σ_R²): 0 segregated, 1 random;
//   Danckwerts (1952)  I = σ² / σ₀²: 1 segregated, 0 uniform;
//   CoV / random-mixture CoV: how many times random (the paper's Figs. 13-14 read this way).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "analysis/concentration_stats.hpp"
#include "analysis/random_mixture.hpp"

namespace analysis {

struct MixingIndices {
  std::string name;
  double variance = 0;                     // σ²
  std::optional<double> segregated_variance;  // σ₀² (none when P is 0 or 1)
  std::optional<double> random_variance;      // σ_R² (none without particle counts)
  std::optional<double> lacey;                // none without σ_R², or when σ₀² ≤ σ_R²
  std::optional<double> danckwerts;           // none when σ₀² is 0
  std::optional<double> cov_over_random;      // none without a baseline, or a baseline CoV of 0
};

// species: the CoV statistics of the used bins; particles: N_k per used bin (empty when
// unknown); baseline: the random-mixture baseline of the same bins (none when unknown).
std::vector<MixingIndices> mixing_indices(const std::vector<SpeciesStats>& species, const std::vector<double>& particles,
                                          const std::optional<Baseline>& baseline);

// The formulas and sources, as written into result.json.
struct IndexDefinition {
  const char* key;
  const char* formula;
  const char* source;
};
const std::vector<IndexDefinition>& mixing_index_definitions();

}  // namespace analysis
