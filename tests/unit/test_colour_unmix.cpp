#include <gtest/gtest.h>

#include "analysis/colour_unmix.hpp"
#include "analysis/labels.hpp"
#include "core/error.hpp"

using namespace analysis;

namespace {

ColourProfile two_species() {
  ColourProfile p;
  p.name = "test";
  p.species = {{"A", {{230, 220, 190}}, 1.0}, {"B", {{40, 90, 190}}, 1.0}};
  p.background = {{20, 20, 20}};
  return p;
}

// s1 A + s2 B as a BGR pixel
cv::Vec3b mix(double s1, double s2) {
  const double a[3] = {190, 220, 230}, b[3] = {190, 90, 40};
  cv::Vec3b v;
  for (int k = 0; k < 3; ++k) v[k] = cv::saturate_cast<std::uint8_t>(s1 * a[k] + s2 * b[k]);
  return v;
}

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
