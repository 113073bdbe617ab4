#include <gtest/gtest.h>

#include <cmath>

#include "analysis/colour_unmix.hpp"
#include "analysis/labels.hpp"
#include "analysis/transparent_split.hpp"
#include "core/error.hpp"
#include "support/two_hues.hpp"

using namespace analysis;

namespace {

using two_hues::mix;
ColourProfile two_species() { return two_hues::profile(); }

double gaussian(int i, double mean, double sd) { return std::exp(-0.5 * (i - mean) * (i - mean) / (sd * sd)); }

}  // namespace

TEST(HistogramValley, TwoGroupsSplitAtTheLowestPointBetweenThem) {
  double h[256];
  for (int i = 0; i < 256; ++i) h[i] = 1000 * gaussian(i, 60, 15) + 1000 * gaussian(i, 180, 15);
  int smoothings = -1;
  const auto v = histogram_valley(h, &smoothings);
  ASSERT_TRUE(v);
  EXPECT_EQ(*v, 120);  // the two groups are mirror images about 120
  EXPECT_EQ(smoothings, 0);
}

TEST(HistogramValley, APileUpInTheFirstBinIsAGroupAndNoiseIsSmoothedAway) {
  double h[256];
  for (int i = 0; i < 256; ++i) h[i] = 5000 * gaussian(i, 0, 4) + 800 * gaussian(i, 170, 20) + 30 + (i % 2 ? 25 : 0);
  int smoothings = 0;
  const auto v = histogram_valley(h, &smoothings);
  ASSERT_TRUE(v);
  EXPECT_GT(smoothings, 0);  // the alternating noise makes a maximum of every other bin
  EXPECT_GT(*v, 20);
  EXPECT_LT(*v, 120);
}

TEST(HistogramValley, OneGroupHasNone) {
  double h[256];
  for (int i = 0; i < 256; ++i) h[i] = 1000 * gaussian(i, 100, 30);
  int smoothings = -1;
  EXPECT_FALSE(histogram_valley(h, &smoothings));
  EXPECT_EQ(smoothings, 0);
  double flat[256] = {};
  EXPECT_FALSE(histogram_valley(flat, nullptr));
}

// Columns of opaque A and of see-through B (opacity 0.3, the bed behind at half light: B over
// A, and B over a half-and-half bed). The larger-share rule gives B over A to A, so B is lost
// among A; split at the valley of B's shares, every pixel gets its own species.
TEST(TransparentSplit, SeeThroughPixelsGoToTheTransparentSpecies) {
  const double alpha = 0.3, behind = 0.5;
  const cv::Vec3b a = mix(1, 0), b_over_a = mix((1 - alpha) * behind, alpha),
                  b_over_mix = mix((1 - alpha) * behind * 0.5, alpha + (1 - alpha) * behind * 0.5);
  cv::Mat3b image(4, 40);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) image(y, x) = x < 20 ? a : x < 30 ? b_over_a : b_over_mix;
  cv::Mat1b labels(image.size(), std::uint8_t(0)), heap(image.size(), std::uint8_t(255));
  const ColourProfile p = two_species();
  unmix_two_species(image, labels, heap, p);
  EXPECT_EQ(labels(0, 25), 0) << "the larger share gives B over A to A";
  const TransparentSplit s = split_transparent(image, labels, heap, p, TransparentOption::parse("B"), nullptr);
  EXPECT_EQ(s.index, 1u);
  EXPECT_FALSE(s.given);
  EXPECT_EQ(s.split_px, 160);
  EXPECT_EQ(s.relabelled_px, 40);  // B over A
  EXPECT_GT(s.threshold, 0.05);
  EXPECT_LT(s.threshold, 0.5);  // B over A is less than half B
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) EXPECT_EQ(labels(y, x), x < 20 ? 0 : 1) << "pixel " << x;
}

TEST(TransparentSplit, WithSharesTheSpeciesPixelsCountToItWholeAndTheOthersKeepTheirShare) {
  cv::Mat3b image(1, 6);
  for (int x = 0; x < 6; ++x) image(0, x) = x < 3 ? mix(1, 0) : mix(0.35, 0.3);
  cv::Mat1b labels(image.size(), std::uint8_t(0)), heap(image.size(), std::uint8_t(255));
  cv::Mat1w shares(image.size(), std::uint16_t(kShareOne / 3));
  const TransparentSplit s =
      split_transparent(image, labels, heap, two_species(), TransparentOption::parse("B=0.25"), &shares);
  EXPECT_TRUE(s.given);
  EXPECT_DOUBLE_EQ(s.threshold, 0.25);
  for (int x = 0; x < 6; ++x) {
    EXPECT_EQ(labels(0, x), x < 3 ? 0 : 1);
    EXPECT_EQ(shares(0, x), x < 3 ? kShareOne / 3 : 0) << "pixel " << x;  // the share is A's
  }
}

TEST(TransparentSplit, OneGroupOfSharesIsRefusedWithHowToGiveTheSplit) {
  cv::Mat3b image(8, 8, mix(1, 0));
  cv::Mat1b labels(image.size(), std::uint8_t(0)), heap(image.size(), std::uint8_t(255));
  try {
    split_transparent(image, labels, heap, two_species(), TransparentOption::parse("B"), nullptr);
    FAIL() << "no valley, no split";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), "--transparent");
    EXPECT_NE(std::string(e.what()).find("--transparent B=SHARE"), std::string::npos) << e.what();
  }
}

TEST(TransparentSplit, RefusesAnUnknownSpeciesABadShareAndGreyLevels) {
  EXPECT_THROW(check_transparent(two_species(), TransparentOption::parse("GLASS")), core::InputError);
  EXPECT_THROW(TransparentOption::parse("B=0"), core::InputError);
  EXPECT_THROW(TransparentOption::parse("B=1"), core::InputError);
  EXPECT_THROW(TransparentOption::parse("B=x"), core::InputError);
  EXPECT_THROW(TransparentOption::parse("=0.3"), core::InputError);
  ColourProfile grey = two_species();
  grey.species[0].colours = {{200, 200, 200}};
  grey.species[1].colours = {{80, 80, 80}};
  try {
    check_transparent(grey, TransparentOption::parse("B"));
    FAIL() << "grey levels cannot be unmixed";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), "--transparent");
  }
}
