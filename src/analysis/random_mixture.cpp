#include "analysis/random_mixture.hpp"

#include <cmath>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <memory>

#include "analysis/concentration_stats.hpp"
#include "core/error.hpp"

namespace analysis {

const char* to_string(BaselineDraw d) { return d == BaselineDraw::Binomial ? "binomial" : "normal"; }

Baseline random_mixture_baseline(const std::vector<double>& particles, const std::vector<double>& overall,
                                 const std::vector<std::string>& names, const BaselineOptions& opt) {
  if (opt.realisations < 2) throw core::InputError("--realisations", "needs at least 2 realisations");
  const std::size_t n = overall.size(), bins = particles.size();
  Baseline out;
  out.realisations = opt.realisations;
  out.seed = opt.seed;
  out.draw = opt.draw;
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), opt.seed);

  std::vector<unsigned> whole(bins);
  for (std::size_t k = 0; k < bins; ++k) whole[k] = static_cast<unsigned>(std::max(1.0, std::round(particles[k])));
  std::vector<std::vector<double>> covs(n);  // (n_species x realisations)
  std::vector<std::vector<double>> frac(n, std::vector<double>(bins));
  std::vector<unsigned> draw(n);
  for (int r = 0; r < opt.realisations; ++r) {
    for (std::size_t k = 0; k < bins; ++k) {
      if (opt.draw == BaselineDraw::Binomial) {
        gsl_ran_multinomial(rng.get(), n, whole[k], overall.data(), draw.data());
        for (std::size_t i = 0; i < n; ++i) frac[i][k] = double(draw[i]) / double(whole[k]);
      } else {
        for (std::size_t i = 0; i < n; ++i) {
          const double p = overall[i];
          frac[i][k] = p + gsl_ran_gaussian(rng.get(), std::sqrt(p * (1 - p) / particles[k]));
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) covs[i].push_back(concentration_stats(frac[i]).cov);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const SpeciesStats s = concentration_stats(covs[i]);
    out.species.push_back({names[i], s.mean, s.std});
  }
  return out;
}

}  // namespace analysis
