#include <cmath>
#include <gtest/gtest.h>

#include <map>
#include <stdexcept>

#include "analysis/concentration_stats.hpp"
#include "analysis/colour_unmix.hpp"
#include "analysis/labels.hpp"
#include "analysis/square_bins.hpp"
#include "core/error.hpp"

using namespace analysis;

TEST(ConcentrationStats, PaperEquationsOneToFour) {
  // C = {0.2, 0.4, 0.6}: μ = 0.4, σ (1/n) = sqrt((0.04 + 0 + 0.04) / 3), CoV = σ / μ
  const auto s = concentration_stats({0.2, 0.4, 0.6});
  EXPECT_NEAR(s.mean, 0.4, 1e-15);
  EXPECT_NEAR(s.std, std::sqrt(0.08 / 3), 1e-15);
  EXPECT_NEAR(s.cov, std::sqrt(0.08 / 3) / 0.4, 1e-14);
  EXPECT_EQ(concentration_stats({0.3, 0.3}).cov, 0.0);
  EXPECT_TRUE(std::isnan(concentration_stats({0.0, 0.0}).cov));  // absent: undefined, not a perfect mix
}

TEST(BinGrid, PixelCentresAreAssignedFromTheBottomLeftCorner) {
  BinGrid g;
  g.bin_px = 10;
  g.origin_px = {5, 100};  // box bottom-left at x = 5, y = 100 (image rows go down)
  EXPECT_EQ(g.col_of(4), -1);
  EXPECT_EQ(g.col_of(5), 0);
  EXPECT_EQ(g.col_of(14), 0);
  EXPECT_EQ(g.col_of(15), 1);
  EXPECT_EQ(g.row_of(99), 0);
  EXPECT_EQ(g.row_of(90), 0);
  EXPECT_EQ(g.row_of(89), 1);
  EXPECT_EQ(g.pixels_in_bin(0, 0), 100);
}

TEST(BinGrid, FractionalBinsCountEveryPixelCentreOnce) {
  BinGrid g;
  g.bin_px = 7.3;
  g.origin_px = {0.4, 60.2};
  // brute-force the pixel centres of a 100 x 61 image into bins; the analytic counts agree
  std::map<std::pair<int, int>, std::int64_t> counted;
  for (int y = 0; y < 61; ++y)
    for (int x = 0; x < 100; ++x) ++counted[{g.col_of(x), g.row_of(y)}];
  int checked = 0;
  for (const auto& [bin, n] : counted) {
    const auto r = g.rect_px(bin.first, bin.second);
    if (r.x < 0 || r.y < 0 || r.x + r.width > 100 || r.y + r.height > 61) continue;  // partly outside
    EXPECT_EQ(g.pixels_in_bin(bin.first, bin.second), n) << bin.first << "," << bin.second;
    ++checked;
  }
  EXPECT_GE(checked, 60);
}

TEST(BinStatistics, CoverageRuleAndExactFractions) {
  // 3 x 1 bins of 10 px: two full bins with 30 % and 70 % species 1, one bin half covered
  cv::Mat1b labels(10, 30, std::uint8_t(0)), heap(10, 30, std::uint8_t(255));
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 10; ++x) labels(y, x) = 1;
  for (int y = 0; y < 7; ++y)
    for (int x = 10; x < 20; ++x) labels(y, x) = 1;
  for (int y = 0; y < 5; ++y)
    for (int x = 20; x < 30; ++x) heap(y, x) = 0;
  BinGrid g;
  g.bin_px = 10;
  g.origin_px = {0, 10};
  const auto counts = count_bins(labels, heap, g, 2);
  ASSERT_EQ(counts.size(), 3u);
  EXPECT_DOUBLE_EQ(counts[2].coverage(), 0.5);
  const auto st = bin_statistics(counts, {"A", "B"}, 0.9);
  ASSERT_EQ(st.used.size(), 2u);
  EXPECT_DOUBLE_EQ(st.fraction[1][0], 0.3);
  EXPECT_DOUBLE_EQ(st.fraction[1][1], 0.7);
  EXPECT_NEAR(st.species[1].mean, 0.5, 1e-15);
  EXPECT_NEAR(st.species[1].cov, 0.4, 1e-14);  // σ = 0.2
  EXPECT_NEAR(st.species[0].cov, 0.4, 1e-14);
  EXPECT_NEAR(st.species[1].fraction, 0.5, 1e-15);
  // at 0.5 the half-covered bin counts too
  EXPECT_EQ(bin_statistics(counts, {"A", "B"}, 0.5).used.size(), 3u);
}

// pixels split by their colour shares count their share to each species, in fixed point;
// those without a share count whole to their label, unclassified ones to neither
TEST(CountBins, SharesSplitPixelsBetweenTheTwoSpecies) {
  cv::Mat1b labels(10, 10, std::uint8_t(1)), heap(10, 10, std::uint8_t(255));
  cv::Mat1w shares(10, 10, kNoShare);
  for (int x = 0; x < 10; ++x) shares(0, x) = kShareOne / 4;  // a row a quarter species 0
  shares(1, 0) = kShareOne;
  shares(1, 1) = 0;
  labels(2, 0) = kUnclassified;
  labels(2, 1) = 0;
  BinGrid g;
  g.bin_px = 10;
  g.origin_px = {0, 10};
  const auto counts = count_bins(labels, heap, g, 2, shares);
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_EQ(counts[0].heap_px, 100);
  EXPECT_EQ(counts[0].unclassified_px, 1);
  EXPECT_DOUBLE_EQ(counts[0].species_px[0], 2.5 + 1 + 1);
  EXPECT_DOUBLE_EQ(counts[0].species_px[1], 7.5 + 1 + 86);
  // no shares: whole pixels, as before
  EXPECT_DOUBLE_EQ(count_bins(labels, heap, g, 2)[0].species_px[0], 1);
  EXPECT_THROW(count_bins(labels, heap, g, 3, shares), std::logic_error);
}

// two species are counted a run of one bin column at a time; any other number pixel by pixel:
// the same counts
TEST(CountBins, TwoSpeciesByRunsCountAsPixelByPixel) {
  cv::RNG rng(3);
  cv::Mat1b labels(37, 53), heap(37, 53);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const int r = rng.uniform(0, 10);
      labels(y, x) = r < 4 ? 0 : r < 8 ? 1 : r < 9 ? kUnclassified : kBackground;
      heap(y, x) = rng.uniform(0, 5) ? 255 : 0;
    }
  BinGrid g;
  g.bin_px = 6.4;
  g.origin_px = {-1.7, 36.2};
  const auto two = count_bins(labels, heap, g, 2), three = count_bins(labels, heap, g, 3);
  ASSERT_EQ(two.size(), three.size());
  for (std::size_t k = 0; k < two.size(); ++k) {
    EXPECT_EQ(two[k].heap_px, three[k].heap_px) << k;
    EXPECT_EQ(two[k].unclassified_px, three[k].unclassified_px) << k;
    EXPECT_EQ(two[k].species_px[0], three[k].species_px[0]) << k;
    EXPECT_EQ(two[k].species_px[1], three[k].species_px[1]) << k;
  }
}

TEST(BinStatistics, NoCoveredBinIsAnInputError) {
  cv::Mat1b labels(10, 10, std::uint8_t(0)), heap(10, 10, std::uint8_t(0));
  heap(0, 0) = 255;
  BinGrid g;
  g.bin_px = 10;
  g.origin_px = {0, 10};
  const auto counts = count_bins(labels, heap, g, 2);
  EXPECT_THROW(bin_statistics(counts, {"A", "B"}, 0.9), core::InputError);
  EXPECT_THROW(bin_statistics(counts, {"A", "B"}, 0.0), core::InputError);
}
