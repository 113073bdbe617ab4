#include <gtest/gtest.h>

#include <vector>

#include "analysis/colour_unmix.hpp"
#include "analysis/labels.hpp"
#include "core/error.hpp"
#include "support/two_hues.hpp"

using namespace analysis;

namespace {

using two_hues::mix;
ColourProfile two_species() { return two_hues::profile(); }

}  // namespace

TEST(ColourUnmix, EachPixelGoesToTheLargerShareWhateverItsShading) {
  // one row: a blend from A to B across eight pixels, at full light and at 40 % light
  const double share_a[8] = {1.0, 0.9, 0.7, 0.55, 0.45, 0.3, 0.1, 0.0};
  cv::Mat3b image(2, 8);
  for (int x = 0; x < 8; ++x) {
    image(0, x) = mix(share_a[x], 1 - share_a[x]);
    image(1, x) = mix(0.4 * share_a[x], 0.4 * (1 - share_a[x]));
  }
  cv::Mat1b labels(2, 8, kUnclassified), heap(2, 8, 255);
  const UnmixStats s = unmix_two_species(image, labels, heap, two_species());
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 8; ++x) EXPECT_EQ(labels(y, x), x < 4 ? 0 : 1) << "row " << y << ", pixel " << x;
  EXPECT_EQ(s.unmixed_px, 16);
  EXPECT_EQ(s.relabelled_px, 16);
}

TEST(ColourUnmix, DarkPixelsHighlightsAndPixelsOutsideTheHeapKeepTheirLabel) {
  cv::Mat3b image(1, 4);
  image(0, 0) = mix(0.08, 0.08);              // a gap: s1 + s2 = 0.16 < 0.2
  image(0, 1) = cv::Vec3b(0, 255, 0);         // pure green: far off the plane of A and B
  image(0, 2) = mix(0.0, 1.0);                // B, but outside the heap
  image(0, 3) = mix(0.2, 0.8);                // B, already labelled B
  cv::Mat1b labels = (cv::Mat1b(1, 4) << kBackground, kUnclassified, 0, 1);
  const cv::Mat1b heap = (cv::Mat1b(1, 4) << 255, 255, 0, 255);
  const UnmixStats s = unmix_two_species(image, labels, heap, two_species());
  EXPECT_EQ(labels(0, 0), kBackground);
  EXPECT_EQ(labels(0, 1), kUnclassified);
  EXPECT_EQ(labels(0, 2), 0);
  EXPECT_EQ(labels(0, 3), 1);
  EXPECT_EQ(s.unmixed_px, 1);
  EXPECT_EQ(s.relabelled_px, 0);
}

// K + s1 (A - K) + s2 (B - K), K the backing, as a BGR pixel
cv::Vec3d on_backing(double s1, double s2) {
  const cv::Vec3d a(190, 220, 230), b(190, 90, 40), k(20, 20, 20);
  return k + s1 * (a - k) + s2 * (b - k);
}

// A row of B with a one-pixel sliver of A, blurred by a three-pixel box (a weighted sum, as
// a lens, a resampling or JPEG's colour subsampling is): no pixel is more A than B any more,
// so the labels lose the sliver; the shares keep its one pixel
TEST(ColourUnmix, SharesKeepASliverThatTheBlurLeavesNowhereAtHalf) {
  const int n = 11;
  std::vector<cv::Vec3d> sharp(n, on_backing(0, 1));
  sharp[5] = on_backing(1, 0);
  cv::Mat3b image(1, n);
  for (int x = 0; x < n; ++x) {
    cv::Vec3d v = sharp[x];
    if (x > 0 && x + 1 < n) v = (sharp[x - 1] + sharp[x] + sharp[x + 1]) / 3;
    for (int c = 0; c < 3; ++c) image(0, x)[c] = cv::saturate_cast<std::uint8_t>(v[c]);
  }
  cv::Mat1b labels(1, n, std::uint8_t(1)), heap(1, n, 255);
  cv::Mat1w shares;
  const UnmixStats s = unmix_two_species(image, labels, heap, two_species(), &shares);
  EXPECT_EQ(s.mode, UnmixMode::Shares);
  EXPECT_EQ(s.shared_px, n);
  double a = 0;
  for (int x = 0; x < n; ++x) {
    EXPECT_EQ(labels(0, x), 1) << "pixel " << x;
    a += double(shares(0, x)) / kShareOne;
  }
  EXPECT_NEAR(a, 1.0, 0.02);  // 8-bit rounding of the blurred colours
  EXPECT_NEAR(double(shares(0, 5)) / kShareOne, 1.0 / 3, 0.01);
}

// An edge blurred into the backing counts to its particle alone; a shaded particle (its
// colour scaled, not mixed with the backing) still counts whole; too dark, off the plane,
// outside the heap or classified as backing: no share (the label counts)
TEST(ColourUnmix, SharesOfEdgesOnTheBackingShadingAndPixelsThatKeepTheirLabel) {
  cv::Mat3b image(1, 7);
  auto bgr = [](const cv::Vec3d& v) {
    return cv::Vec3b(cv::saturate_cast<std::uint8_t>(v[0]), cv::saturate_cast<std::uint8_t>(v[1]), cv::saturate_cast<std::uint8_t>(v[2]));
  };
  image(0, 0) = bgr(on_backing(0.5, 0));      // half A, half backing
  image(0, 1) = bgr(on_backing(0, 0.4));      // 40 % B on the backing
  image(0, 2) = mix(0.55, 0);                 // A in shade
  image(0, 3) = bgr(on_backing(0.05, 0.05));  // the backing showing through a gap
  image(0, 4) = cv::Vec3b(0, 255, 0);         // pure green
  image(0, 5) = mix(1, 0);                    // A, outside the heap
  image(0, 6) = bgr(on_backing(0.3, 0));      // 30 % A on the backing, classified as backing
  cv::Mat1b labels = (cv::Mat1b(1, 7) << kUnclassified, kUnclassified, 0, kBackground, kUnclassified, 0, kBackground);
  const cv::Mat1b heap = (cv::Mat1b(1, 7) << 255, 255, 255, 255, 255, 0, 255);
  cv::Mat1w shares;
  const UnmixStats s = unmix_two_species(image, labels, heap, two_species(), &shares);
  EXPECT_NEAR(double(shares(0, 0)) / kShareOne, 1.0, 0.01);
  EXPECT_NEAR(double(shares(0, 1)) / kShareOne, 0.0, 0.01);
  EXPECT_NEAR(double(shares(0, 2)) / kShareOne, 1.0, 0.01);
  for (int x = 3; x < 7; ++x) EXPECT_EQ(shares(0, x), kNoShare) << "pixel " << x;
  EXPECT_EQ(s.shared_px, 3);
}

TEST(ColourUnmix, ModesByName) {
  EXPECT_EQ(unmix_mode_from("labels", "--unmix"), UnmixMode::Labels);
  EXPECT_EQ(unmix_mode_from("shares", "--unmix"), UnmixMode::Shares);
  EXPECT_STREQ(to_string(UnmixMode::Shares), "shares");
  try {
    unmix_mode_from("soft", "--unmix");
    FAIL() << "an unknown mode was accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), "--unmix");
  }
}

TEST(ColourUnmix, RefusesOtherThanTwoSpeciesAndGreyLevels) {
  ColourProfile three = two_species();
  three.species.push_back({"C", {{200, 40, 40}}, 1.0});
  EXPECT_THROW(check_unmixable(three), core::InputError);
  ColourProfile grey = two_species();
  grey.species[0].colours = {{220, 220, 220}};
  grey.species[1].colours = {{90, 90, 90}};
  try {
    check_unmixable(grey);
    FAIL() << "grey levels were accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), "--unmix");
    EXPECT_NE(std::string(e.what()).find("grey levels"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(check_unmixable(two_species()));
}
