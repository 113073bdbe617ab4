// The random-mixture baseline (the paper's equation 5): the CoV a perfectly random mixture
// of the same overall composition would show on the same bins.
#pragma once
#include <string>
#include <vector>

namespace analysis {

enum class BaselineDraw { Binomial, Normal };

struct BaselineOptions {
  int realisations = 100;
  unsigned long seed = 1;
  BaselineDraw draw = BaselineDraw::Binomial;
};

struct BaselineSpecies {
  std::string name;
  double cov = 0;     // mean over realisations
  double cov_sd = 0;  // sd over realisations
};

struct Baseline {
  int realisations = 0;
  unsigned long seed = 0;
  BaselineDraw draw = BaselineDraw::Binomial;
  std::string generator = "gsl_rng_mt19937";
  std::vector<BaselineSpecies> species;
};

// particles: N_k per used bin (rounded to whole particles, at least 1); overall: P_i per
// species (summing to 1). Binomial mode draws each bin's counts from a multinomial(N_k, P)
// (a binomial for two species); normal mode draws each species' fraction from
// normal(P_i, sqrt(P_i (1 − P_i) / N_k)) independently, as the paper did.
Baseline random_mixture_baseline(const std::vector<double>& particles, const std::vector<double>& overall,
                                 const std::vector<std::string>& names, const BaselineOptions& options);

const char* to_string(BaselineDraw d);

}  // namespace analysis
