#include <gtest/gtest.h>

#include <cmath>

#include "analysis/grey_levels.hpp"
#include "analysis/labels.hpp"
#include "core/error.hpp"

using namespace analysis;

namespace {

// counts of p N(m, s) over the 256 levels, for n samples in all
void add_normal(double (&h)[256], double n, double m, double s) {
  for (int i = 0; i < 256; ++i) h[i] += n * std::exp(-0.5 * (i - m) * (i - m) / (s * s)) / (s * std::sqrt(2 * M_PI));
}

ColourProfile grey_pair() {
  ColourProfile p;
  p.name = "grey";
  p.species = {{"DARK", {{100, 100, 100}}, 1.0}, {"LIGHT", {{220, 220, 220}}, 1.0}};
  p.background = {{20, 20, 20}};
  return p;
}

}  // namespace

// For two normal groups of different spreads the minimum-error threshold lies near where
// their weighted densities cross (found here by bisection; a few levels off, as each group's
// spread is that of its truncated part), and two groups fit far better than one.
TEST(GreyLevels, TheThresholdOfTwoNormalGroupsIsWhereTheirDensitiesCross) {
  double h[256] = {};
  add_normal(h, 4e5, 80, 12);
  add_normal(h, 6e5, 150, 30);
  double d = 0;
  const auto t = minimum_error_threshold(h, &d);
  ASSERT_TRUE(t.has_value());
  auto gap = [](double x) {
    return 0.4 / 12 * std::exp(-0.5 * (x - 80) * (x - 80) / 144) - 0.6 / 30 * std::exp(-0.5 * (x - 150) * (x - 150) / 900);
  };
  double lo = 80, hi = 150;  // gap > 0 at the dark mean, < 0 at the light one
  for (int k = 0; k < 60; ++k) (gap((lo + hi) / 2) > 0 ? lo : hi) = (lo + hi) / 2;
  EXPECT_NEAR(*t + 0.5, lo, 5.0);  // the split lies between level t and t + 1
  EXPECT_GT(d, 2 * kMinTwoGroupGain);
}

TEST(GreyLevels, OneGroupShowsNoClearSplit) {
  double h[256] = {};
  add_normal(h, 1e6, 120, 20);
  double d = 0;
  minimum_error_threshold(h, &d);
  EXPECT_LT(d, kMinTwoGroupGain);
  double empty[256] = {};
  EXPECT_FALSE(minimum_error_threshold(empty, &d).has_value());
}

// Shaded discs (Lambertian, with a fifth ambient) of a light and a dark species on a dark
// backing: nearest-level labels give the light discs' flanks to the dark species; the split
// at the image's own threshold gives most of them back.
TEST(GreyLevels, SplittingAtThePhotosOwnLevelGivesTheLightFlanksBack) {
  const int r = 9, pitch = 2 * r + 2, nx = 12, ny = 6;
  cv::Mat3b image(ny * pitch, nx * pitch, cv::Vec3b(20, 20, 20));
  cv::Mat1b truth(image.size(), kBackground);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const bool light = (i * 7 + j * 3) % 5 < 3;  // 60 % light discs, scattered
      const double albedo = light ? 220 : 100;
      for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x) {
          const double rho2 = double(x * x + y * y) / (r * r);
          if (rho2 >= 1) continue;
          const auto v = static_cast<std::uint8_t>(std::lround(albedo * (0.2 + 0.8 * std::sqrt(1 - rho2))));
          const int py = j * pitch + r + 1 + y, px = i * pitch + r + 1 + x;
          image(py, px) = cv::Vec3b(v, v, v);
          truth(py, px) = light ? 1 : 0;
        }
    }
  // nearest of the profile's levels (20 backing, 100 dark, 220 light)
  cv::Mat1b labels(image.size());
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const int g = image(y, x)[0];
      labels(y, x) = g < 60 ? kBackground : g <= 160 ? 0 : 1;
    }
  const cv::Mat1b heap(image.size(), 255);
  auto light_share = [&](const cv::Mat1b& l) {
    double n = 0, light = 0, truth_light = 0;
    for (int y = 0; y < l.rows; ++y)
      for (int x = 0; x < l.cols; ++x)
        if (l(y, x) <= 1) ++n, light += l(y, x) == 1, truth_light += truth(y, x) == 1;
    return std::pair{light / n, truth_light / n};
  };
  const auto [nearest, truth_nearest] = light_share(labels);
  const GreySplit g = split_grey_levels(image, labels, heap, grey_pair(), GreyThreshold{});
  const auto [split, truth_split] = light_share(labels);
  EXPECT_EQ(g.light, 1u);
  EXPECT_GT(g.gain, kMinTwoGroupGain);
  // the flanks lost, then given back but for the thin outer rims darker than the dark
  // species' lit level
  const double lost = truth_nearest - nearest, left = std::abs(split - truth_split);
  EXPECT_GT(lost, 0.15);
  EXPECT_LT(left, 0.4 * lost) << "nearest level " << nearest << ", split " << split << ", truth " << truth_split;
  EXPECT_GT(g.relabelled_px, 0);
  // a level given by hand is used as given
  const GreySplit fixed = split_grey_levels(image, labels, heap, grey_pair(), GreyThreshold::parse("150"));
  EXPECT_EQ(fixed.threshold, 150);
  EXPECT_EQ(fixed.gain, 0);
}

// Unclassified heap pixels (beyond every level's rejection distance) brighter than the split
// are the light species; darker ones, and pixels outside the heap, keep their label.
TEST(GreyLevels, UnclassifiedPixelsBrighterThanTheSplitAreTheLightSpecies) {
  cv::Mat3b image(1, 8);
  const std::uint8_t level[8] = {90, 95, 100, 180, 190, 250, 40, 250};
  const std::uint8_t label[8] = {0, 0, 0, 1, 1, kUnclassified, kUnclassified, kUnclassified};
  cv::Mat1b labels(1, 8), heap(1, 8, 255);
  for (int x = 0; x < 8; ++x) image(0, x) = cv::Vec3b::all(level[x]), labels(0, x) = label[x];
  heap(0, 7) = 0;  // outside the heap
  const GreySplit g = split_grey_levels(image, labels, heap, grey_pair(), GreyThreshold::parse("140"));
  const std::uint8_t want[8] = {0, 0, 0, 1, 1, 1, kUnclassified, kUnclassified};
  for (int x = 0; x < 8; ++x) EXPECT_EQ(labels(0, x), want[x]) << "pixel " << x;
  EXPECT_EQ(g.split_px, 6);
  EXPECT_EQ(g.relabelled_px, 1);
}

TEST(GreyLevels, AFlatGreyPhotoIsRefusedNamingTheOption) {
  cv::Mat3b image(20, 20, cv::Vec3b(120, 120, 120));
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) image(y, x) = cv::Vec3b::all(std::uint8_t(115 + (x * 3 + y * 7) % 11));
  cv::Mat1b labels(image.size(), 0), heap(image.size(), 255);
  try {
    split_grey_levels(image, labels, heap, grey_pair(), GreyThreshold{});
    FAIL() << "no refusal";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), "--grey-threshold");
    EXPECT_NE(std::string(e.what()).find("no two groups"), std::string::npos) << e.what();
  }
}

TEST(GreyLevels, ThresholdTextAndWhichProfilesItSplits) {
  EXPECT_EQ(GreyThreshold::parse("auto").mode, GreyThreshold::Mode::Auto);
  EXPECT_EQ(GreyThreshold::parse("profile").mode, GreyThreshold::Mode::Profile);
  EXPECT_EQ(GreyThreshold::parse("0").level, 0);
  EXPECT_EQ(GreyThreshold::parse("254").level, 254);
  for (const char* bad : {"255", "-1", "12x", "", "1e2"}) EXPECT_THROW(GreyThreshold::parse(bad), core::InputError) << bad;

  EXPECT_TRUE(differ_in_brightness_only(grey_pair()));
  ColourProfile beige = grey_pair();
  beige.species[0].colours = {{110, 100, 90}};
  beige.species[1].colours = {{220, 200, 180}};
  EXPECT_TRUE(differ_in_brightness_only(beige));  // two shades of one hue
  ColourProfile colours = grey_pair();
  colours.species[0].colours = {{50, 105, 200}};
  EXPECT_FALSE(differ_in_brightness_only(colours));
  ColourProfile three = grey_pair();
  three.species.push_back({"THIRD", {{160, 160, 160}}, 1.0});
  EXPECT_FALSE(differ_in_brightness_only(three));
}
