// Mixing indices and the grid-offset spread on inputs whose answer is worked out by hand.
#include <cmath>
#include <gtest/gtest.h>

#include "analysis/grid_offsets.hpp"
#include "analysis/labels.hpp"
#include "analysis/layer_bins.hpp"
#include "analysis/mixing_indices.hpp"
#include "core/error.hpp"

using namespace analysis;

namespace {
SpeciesStats stats(const char* name, double fraction, double mean, double std) {
  SpeciesStats s;
  s.name = name, s.fraction = fraction, s.mean = mean, s.std = std, s.cov = std / mean;
  return s;
}
}  // namespace

TEST(MixingIndices, HandWorkedValues) {
  // P = 0.25, σ = 0.1, bins of 100 and 50 particles: σ₀² = 0.1875, mean(1/N) = 0.015,
  // σ_R² = 0.0028125, M = (0.1875 − 0.01) / (0.1875 − 0.0028125), I = 0.01 / 0.1875
  Baseline b;
  b.species = {{"A", 0.2, 0.01}, {"B", 0.05, 0.01}};
  const auto m = mixing_indices({stats("A", 0.25, 0.25, 0.1), stats("B", 0.75, 0.75, 0.1)}, {100, 50}, b);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[0].variance, 0.01);
  EXPECT_DOUBLE_EQ(*m[0].segregated_variance, 0.1875);
  EXPECT_DOUBLE_EQ(*m[0].random_variance, 0.0028125);
  EXPECT_NEAR(*m[0].lacey, 0.1775 / 0.1846875, 1e-14);
  EXPECT_NEAR(*m[0].danckwerts, 0.01 / 0.1875, 1e-14);
  EXPECT_NEAR(*m[0].cov_over_random, (0.1 / 0.25) / 0.2, 1e-14);
  // two species: the same σ, P(1 − P) and so the same Lacey and Danckwerts for both
  EXPECT_NEAR(*m[1].lacey, *m[0].lacey, 1e-14);
  EXPECT_NEAR(*m[1].danckwerts, *m[0].danckwerts, 1e-14);
  EXPECT_NEAR(*m[1].cov_over_random, (0.1 / 0.75) / 0.05, 1e-14);
}

TEST(MixingIndices, FullySegregatedAndRandomEnds) {
  // pure bins: σ² = P(1 − P), so M = 0 and I = 1
  const double p = 0.4, s = std::sqrt(p * (1 - p));
  auto m = mixing_indices({stats("A", p, p, s)}, {200, 200}, std::nullopt);
  EXPECT_NEAR(*m[0].lacey, 0.0, 1e-14);
  EXPECT_NEAR(*m[0].danckwerts, 1.0, 1e-14);
  EXPECT_FALSE(m[0].cov_over_random);  // no baseline
  // the random mixture's own variance: M = 1
  const double sr = std::sqrt(p * (1 - p) / 200);
  m = mixing_indices({stats("A", p, p, sr)}, {200, 200}, std::nullopt);
  EXPECT_NEAR(*m[0].lacey, 1.0, 1e-14);
}

TEST(MixingIndices, UndefinedWhereTheFormulaIs) {
  // no particle counts (an image without particle diameters): no σ_R², no Lacey
  auto m = mixing_indices({stats("A", 0.5, 0.5, 0.1)}, {}, std::nullopt);
  EXPECT_FALSE(m[0].random_variance);
  EXPECT_FALSE(m[0].lacey);
  EXPECT_NEAR(*m[0].danckwerts, 0.04, 1e-14);
  // one particle a bin: σ_R² = σ₀², Lacey's denominator is 0
  m = mixing_indices({stats("A", 0.5, 0.5, 0.1)}, {1, 1}, std::nullopt);
  EXPECT_FALSE(m[0].lacey);
  // a species everywhere (P = 1): σ₀² = 0, nothing defined
  m = mixing_indices({stats("A", 1.0, 1.0, 0.0)}, {10}, std::nullopt);
  EXPECT_FALSE(m[0].segregated_variance);
  EXPECT_FALSE(m[0].danckwerts);
  EXPECT_FALSE(m[0].lacey);
}

namespace {
// 100 x 60 mm at 4 px/mm, all heap; vertical stripes 10 mm wide, A from x = 0.
void stripes(cv::Mat1b& labels, cv::Mat1b& heap) {
  labels.create(240, 400);
  heap = cv::Mat1b(240, 400, std::uint8_t(255));
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) labels(y, x) = (x / 40) % 2 ? 1 : 0;
}
const std::vector<std::string> kNames = {"A", "B"};
// the stripes' grid: 10 mm bins at 4 px/mm, anchored at the image's bottom-left corner
BinGrid stripe_grid() {
  BinGrid g;
  g.bin_px = 40;
  g.origin_px = {0, 240};
  return g;
}
}  // namespace

TEST(GridOffsets, StripesGiveTheirAnalyticCovAtEachShift) {
  cv::Mat1b labels, heap;
  stripes(labels, heap);
  const BinGrid g = stripe_grid();
  const auto r = image_grid_offsets(labels, heap, g, 10.0, kNames, 0.9, 4);
  ASSERT_EQ(r.offsets.size(), 16u);
  EXPECT_DOUBLE_EQ(r.step_mm, 2.5);
  for (const auto& o : r.offsets) {
    const int i = static_cast<int>(std::lround(o.dx_mm / 2.5));
    // bins wholly inside the image: 10 columns at i = 0, else 9; 6 rows at j = 0, else 5
    const std::size_t cols = i == 0 ? 10 : 9, rows = o.dy_mm == 0 ? 6 : 5;
    EXPECT_EQ(o.bins_used, cols * rows) << o.dx_mm << "," << o.dy_mm;
    // along x the bins hold A shares a, 1 − a, a, ... with a = 1 − i/4 (i = 2: every bin half and half)
    const double a = 1.0 - i / 4.0;
    double mean = 0, ss = 0;
    for (std::size_t c = 0; c < cols; ++c) mean += (c % 2 ? 1 - a : a);
    mean /= double(cols);
    for (std::size_t c = 0; c < cols; ++c) ss += std::pow((c % 2 ? 1 - a : a) - mean, 2);
    EXPECT_NEAR(o.cov[0], std::sqrt(ss / double(cols)) / mean, 1e-12) << o.dx_mm << "," << o.dy_mm;
  }
  EXPECT_NEAR(r.offsets[0].cov[0], 1.0, 1e-12);  // anchored: pure bins
  EXPECT_NEAR(r.species[0].min, 0.0, 1e-12);     // shifted half a bin: every bin 50/50
  EXPECT_NEAR(r.species[0].max, 1.0, 1e-12);
  EXPECT_EQ(r.species[0].offsets, 16u);
}

// analyse takes its main bins from the offsets' cells: every count must be count_bins' own
TEST(GridOffsets, ShiftedBinsAreTheCountsOfTheirGridBinByBin) {
  cv::Mat1b labels(300, 420), heap(300, 420, std::uint8_t(0));
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      labels(y, x) = ((x * 5 + y * 17) % 13) < 5 ? 0 : (x + y) % 29 == 0 ? kUnclassified : 1;
      heap(y, x) = (y > 300 - 0.7 * x && y > 0.5 * x - 40) ? 255 : 0;
    }
  BinGrid g;
  g.bin_px = 41.7;
  g.origin_px = {2.6, 298.1};
  for (const int steps : {1, 4, 7}) {
    const FineCells fine = count_fine_cells(labels, heap, g, 2, steps);
    for (int j = 0; j < steps; j += 3)
      for (int i = 0; i < steps; i += 2) {
        BinGrid s = g;
        s.origin_px.x += i * (g.bin_px / steps);
        s.origin_px.y -= j * (g.bin_px / steps);
        const auto expected = count_bins(labels, heap, s, 2), got = shifted_bins(fine, i, j, 2);
        ASSERT_EQ(got.size(), expected.size()) << steps << " " << i << "," << j;
        for (std::size_t k = 0; k < got.size(); ++k) {
          EXPECT_EQ(got[k].col, expected[k].col);
          EXPECT_EQ(got[k].row, expected[k].row);
          EXPECT_EQ(got[k].bin_px, expected[k].bin_px);
          EXPECT_EQ(got[k].heap_px, expected[k].heap_px);
          EXPECT_EQ(got[k].unclassified_px, expected[k].unclassified_px);
          EXPECT_EQ(got[k].species_px, expected[k].species_px);
        }
      }
  }
}

TEST(GridOffsets, EachShiftEqualsCountingItsOwnGrid) {
  // a scattered pattern and a bin of 37.3 px: the cells summed must give what counting the
  // shifted grid directly gives
  cv::Mat1b labels(300, 420), heap(300, 420, std::uint8_t(0));
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      labels(y, x) = ((x * 7 + y * 13) % 11) < 4 ? 0 : 1;
      heap(y, x) = (y > 300 - 0.6 * x && y > 0.6 * x - 30) ? 255 : 0;  // a heap-like wedge
    }
  BinGrid g;
  g.bin_px = 37.3;
  g.origin_px = {3.2, 297.6};
  const int steps = 3;
  const auto r = image_grid_offsets(labels, heap, g, 10.0, kNames, 0.9, steps);
  for (int j = 0; j < steps; ++j)
    for (int i = 0; i < steps; ++i) {
      BinGrid s = g;
      s.origin_px.x += i * (g.bin_px / steps);
      s.origin_px.y -= j * (g.bin_px / steps);
      const auto st = bin_statistics(count_bins(labels, heap, s, 2), kNames, 0.9);
      const auto& o = r.offsets[j * steps + i];
      EXPECT_EQ(o.bins_used, st.used.size());
      EXPECT_DOUBLE_EQ(o.cov[0], st.species[0].cov);
      EXPECT_DOUBLE_EQ(o.cov[1], st.species[1].cov);
    }
}

TEST(GridOffsets, StepsOutsideTheirRangeAreRefused) {
  cv::Mat1b labels, heap;
  stripes(labels, heap);
  const BinGrid g = stripe_grid();
  EXPECT_THROW(image_grid_offsets(labels, heap, g, 10.0, kNames, 0.9, 0), core::InputError);
  EXPECT_THROW(image_grid_offsets(labels, heap, g, 10.0, kNames, 0.9, 17), core::InputError);
}

TEST(GridOffsets, LayerBinsShiftedLikeImageBins) {
  // bodies on a 1 mm lattice, 100 mm wide, 40 mm high, in vertical stripes 10 mm wide
  std::vector<CountedBody> bodies;
  for (double z = 0.5; z < 40; z += 1)
    for (double y = 0.5; y < 2; y += 1)
      for (double x = 0.5; x < 100; x += 1)
        bodies.push_back({x / 1000, y / 1000, z / 1000, 0.5e-3, (int(x) / 10) % 2 ? 1u : 0u});
  LayerOptions o;
  o.bin_mm = 10;
  o.box_x_max = 0.1;
  o.grid_offset_steps = 2;
  const auto r = layer_bins(bodies, kNames, {"front", 0, 2}, o);
  ASSERT_TRUE(r.grid_offsets);
  const auto& g = *r.grid_offsets;
  ASSERT_EQ(g.offsets.size(), 4u);
  EXPECT_NEAR(g.offsets[0].cov[0], r.species[0].cov, 1e-15);  // (0, 0) is the anchored grid
  EXPECT_NEAR(g.offsets[0].cov[0], 1.0, 1e-12);
  EXPECT_NEAR(g.offsets[1].cov[0], 0.0, 1e-12);  // 5 mm right: every bin half and half
  // bins past the left wall or below the floor are part empty: 9 columns, 4 rows at the surface
  // (the top row, 35-45 mm, is half above the bed at j = 1)
  EXPECT_EQ(g.offsets[1].bins_used, 9u * 4u);
  EXPECT_EQ(g.offsets[2].bins_used, 10u * 3u);
  EXPECT_FALSE(g.offsets[1].cov.empty());
  EXPECT_TRUE(r.baseline.species.size() == 2);  // the main result keeps its baseline
  o.grid_offset_steps = -1;  // a step count out of range is refused by layer_bins itself
  EXPECT_THROW(layer_bins(bodies, kNames, {"front", 0, 2}, o), core::InputError);
}
