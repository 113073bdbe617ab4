#include <cmath>
#include <gtest/gtest.h>

#include "analysis/random_mixture.hpp"

using namespace analysis;

// For equal N per bin the CoV of a random mixture is sqrt(P(1-P)/N) / P = sqrt((1-P)/(P N))
// (up to the small bias of the sample sd over a finite number of bins).
TEST(RandomMixture, BinomialMatchesAnalyticCov) {
  const double P = 0.3, N = 400;
  const std::vector<double> particles(400, N);
  BaselineOptions o;
  o.realisations = 200;
  const auto b = random_mixture_baseline(particles, {P, 1 - P}, {"A", "B"}, o);
  EXPECT_NEAR(b.species[0].cov, std::sqrt((1 - P) / (P * N)), 0.02 * std::sqrt((1 - P) / (P * N)));
  EXPECT_NEAR(b.species[1].cov, std::sqrt(P / ((1 - P) * N)), 0.02 * std::sqrt(P / ((1 - P) * N)));
  EXPECT_GT(b.species[0].cov_sd, 0);
}

TEST(RandomMixture, NormalDrawMatchesToo) {
  const double P = 0.5, N = 100;
  BaselineOptions o;
  o.draw = BaselineDraw::Normal;
  o.realisations = 200;
  const auto b = random_mixture_baseline(std::vector<double>(300, N), {P, 1 - P}, {"A", "B"}, o);
  EXPECT_NEAR(b.species[0].cov, std::sqrt((1 - P) / (P * N)), 0.02 * std::sqrt((1 - P) / (P * N)));
}

TEST(RandomMixture, ReproducibleBySeed) {
  const std::vector<double> n = {50, 80, 120, 90};
  BaselineOptions o;
  const auto a = random_mixture_baseline(n, {0.4, 0.6}, {"A", "B"}, o);
  const auto b = random_mixture_baseline(n, {0.4, 0.6}, {"A", "B"}, o);
  EXPECT_EQ(a.species[0].cov, b.species[0].cov);
  o.seed = 2;
  const auto c = random_mixture_baseline(n, {0.4, 0.6}, {"A", "B"}, o);
  EXPECT_NE(a.species[0].cov, c.species[0].cov);
}
