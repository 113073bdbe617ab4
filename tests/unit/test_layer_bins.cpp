// Layer binning on constructed particle sets whose answer is known.
#include <cmath>
#include <gtest/gtest.h>
#include <random>

#include "analysis/layer_bins.hpp"
#include "analysis/random_mixture.hpp"
#include "core/error.hpp"
#include "report/layers_report.hpp"

using namespace analysis;

namespace {
// A dense bed 100 mm wide, 40 mm high, 16 mm deep: bodies of r = 0.5 mm on a 1 mm lattice.
// species(x, z) picks each body's species.
template <class F>
std::vector<CountedBody> bed(F species, double height_mm = 40) {
  std::vector<CountedBody> out;
  for (double z = 0.5; z < height_mm; z += 1)
    for (double y = 0.5; y < 16; y += 1)
      for (double x = 0.5; x < 100; x += 1) out.push_back({x / 1000, y / 1000, z / 1000, 0.5e-3, species(x, y, z)});
  return out;
}
LayerOptions options(double bin_mm = 10) {
  LayerOptions o;
  o.bin_mm = bin_mm;
  o.box_x_max = 0.1;
  o.baseline.realisations = 200;
  return o;
}
const std::vector<std::string> kNames = {"A", "B"};
}  // namespace

TEST(LayerBins, PerfectlyLayeredHeapHasCovOne) {
  // A in the left half, B in the right: every bin is pure, so C = 0 or 1 in equal numbers,
  // μ = 0.5, σ = 0.5 and CoV = 1 for both species
  const auto bodies = bed([](double x, double, double) { return x < 50 ? 0u : 1u; });
  const auto r = layer_bins(bodies, kNames, {"front", 0, 2}, options());
  ASSERT_EQ(r.used.size(), 40u);  // 10 columns x 4 rows, all full
  EXPECT_NEAR(r.species[0].mean, 0.5, 1e-12);
  EXPECT_NEAR(r.species[0].cov, 1.0, 1e-12);
  EXPECT_NEAR(r.species[1].cov, 1.0, 1e-12);
  EXPECT_EQ(r.bodies_in_layer, 100 * 40 * 2);
  for (auto k : r.used) EXPECT_EQ(r.bins[k].total(), 200);  // 10 x 10 x 2 bodies a bin
}

TEST(LayerBins, QuarterLayeringGivesItsAnalyticCov) {
  // A in the bottom row of bins only (1 of 4 rows): C_A = 1 in 10 bins, 0 in 30;
  // μ = 1/4, σ = sqrt(1/4 * 3/4), CoV_A = sqrt(3); CoV_B = sqrt(1/4*3/4)/(3/4) = 1/sqrt(3)
  const auto bodies = bed([](double, double, double z) { return z < 10 ? 0u : 1u; });
  const auto r = layer_bins(bodies, kNames, {"middle", 7, 9}, options());
  EXPECT_NEAR(r.species[0].cov, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(r.species[1].cov, 1 / std::sqrt(3.0), 1e-12);
}

TEST(LayerBins, RandomMixtureSitsOnItsBaseline) {
  std::mt19937 rng(5);
  const auto bodies = bed([&](double, double, double) { return rng() % 2 ? 1u : 0u; });
  const auto r = layer_bins(bodies, kNames, {"front", 0, 4}, options(5));
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(r.species[i].cov, r.baseline.species[i].cov, 3 * r.baseline.species[i].cov_sd) << kNames[i];
    EXPECT_GT(r.baseline.species[i].cov, 0);
  }
}

TEST(LayerBins, BinsOnTheFreeSurfaceAreLeftOutAsDocumented) {
  // a bed 35 mm high: the top row of 10 mm bins (30-40 mm) is half full (coverage 0.5) and
  // is used only when min_coverage allows it
  const auto bodies = bed([](double x, double, double) { return x < 50 ? 0u : 1u; }, 35);
  auto o = options();
  const auto strict = layer_bins(bodies, kNames, {"front", 0, 2}, o);
  EXPECT_EQ(strict.used.size(), 30u);
  for (const auto& b : strict.bins)
    if (b.row == 3) {
      EXPECT_NEAR(b.coverage, 0.5, 0.01);
    }
  o.min_coverage = 0.4;
  EXPECT_EQ(layer_bins(bodies, kNames, {"front", 0, 2}, o).used.size(), 40u);
  // a body counts in the bin holding its centre, so the bins below have all their bodies
  for (auto k : strict.used) EXPECT_EQ(strict.bins[k].total(), 200);
}

TEST(LayerBins, BadLayersAndEmptyResultsAreRefused) {
  EXPECT_THROW(parse_layer("front"), core::InputError);
  EXPECT_THROW(parse_layer("front:2:1"), core::InputError);
  EXPECT_THROW(parse_layer("front:a:1"), core::InputError);
  const auto l = parse_layer("mid:7:9.5");
  EXPECT_EQ(l.name, "mid");
  EXPECT_DOUBLE_EQ(l.to_mm, 9.5);
  const auto bodies = bed([](double, double, double) { return 0u; }, 5);
  EXPECT_THROW(layer_bins(bodies, kNames, {"deep", 20, 30}, options()), core::InputError);  // no body there
  EXPECT_THROW(layer_bins(bodies, kNames, {"front", 0, 2}, options(10)), core::InputError);  // no bin full
}

// The baseline with each bin's own N_k: E[σ²] = (1 - 1/n) mean_k P(1-P)/N_k for binomial
// fractions about their sample mean, so E[CoV] ≈ sqrt(that) / P.
TEST(LayerBins, BaselineWithUnequalBinCountsMatchesTheAnalyticExpectation) {
  std::vector<double> n;
  for (int k = 0; k < 400; ++k) n.push_back(50 + (k % 7) * 40);
  const double P = 0.4;
  double mean_var = 0;
  for (double v : n) mean_var += P * (1 - P) / v;
  mean_var /= double(n.size());
  const double expected = std::sqrt(mean_var * (1 - 1.0 / double(n.size()))) / P;
  BaselineOptions o;
  o.realisations = 400;
  o.seed = 9;
  const auto b = random_mixture_baseline(n, {P, 1 - P}, {"A", "B"}, o);
  EXPECT_NEAR(b.species[0].cov, expected, 0.02 * expected);
  const auto again = random_mixture_baseline(n, {P, 1 - P}, {"A", "B"}, o);
  EXPECT_EQ(b.species[0].cov, again.species[0].cov);  // reproducible by seed
}

TEST(FreeSurface, BodiesInFlightMakeNoSpike) {
  // a 10 mm bed, one body resting on it and one still in flight 6 mm above it
  auto bodies = bed([](double, double, double) { return 0u; }, 10);
  bodies.push_back({0.0305, 0.008, 0.0105, 0.5e-3, 0});  // resting: top 11 mm
  bodies.push_back({0.0705, 0.008, 0.0165, 0.5e-3, 0});  // in flight: top 17 mm
  std::vector<const CountedBody*> ptrs;
  for (const auto& b : bodies) ptrs.push_back(&b);
  const auto s = free_surface(ptrs, 0, 0.1);
  ASSERT_GE(s.top.size(), 100u);
  EXPECT_NEAR(s.top[30], 0.011, 1e-12);  // the resting body is surface
  EXPECT_NEAR(s.top[70], 0.010, 1e-12);  // the flying one is not
  EXPECT_NEAR(s.top[50], 0.010, 1e-12);
  // a lone body on the floor is held up by the floor
  const CountedBody lone{0.05, 0.008, 0.0005, 0.5e-3, 0};
  EXPECT_NEAR(free_surface({&lone}, 0, 0.1).top[50], 0.001, 1e-12);
}

TEST(LayerBins, ASpeciesInNoBinIsWarnedOfNotReportedAsPerfectlyMixed) {
  const auto bodies = bed([](double, double, double) { return 0u; });  // A only
  const auto r = layer_bins(bodies, kNames, {"front", 0, 2}, options());
  EXPECT_EQ(r.species[1].mean, 0.0);
  EXPECT_TRUE(std::isnan(r.species[1].cov));
  const std::string text = report::layers_summary_text({r});
  EXPECT_NE(text.find("warning    species B is in no bin of layer front: its CoV is undefined (written as null)"), std::string::npos) << text;
  EXPECT_EQ(text.find("species A is in no bin"), std::string::npos);
}
