#include <gtest/gtest.h>

#include "analysis/auto_profile.hpp"
#include "analysis/labels.hpp"
#include "analysis/segmentation.hpp"
#include "core/error.hpp"

using namespace analysis;

namespace {
ColourProfile two_species() {
  ColourProfile p;
  p.species = {{"A", {{230, 220, 190}}, 1.0}, {"B", {{40, 90, 190}}, 1.0}};
  p.background = {{20, 20, 20}};
  p.rejection_distance = 20;
  return p;
}
}  // namespace

TEST(Segmentation, ExactReferenceColoursGetTheirLabel) {
  const ColourClassifier c(two_species());
  EXPECT_EQ(c.classify(190, 220, 230), 0);  // BGR order
  EXPECT_EQ(c.classify(190, 90, 40), 1);
  EXPECT_EQ(c.classify(20, 20, 20), kBackground);
}

TEST(Segmentation, FarColoursAreUnclassified) {
  const ColourClassifier c(two_species());
  EXPECT_EQ(c.classify(0, 255, 0), kUnclassified);    // pure green
  EXPECT_EQ(c.classify(0, 0, 255), kUnclassified);    // pure red
}

TEST(Segmentation, NearbyShadesGoToTheNearestReference) {
  const ColourClassifier c(two_species());
  EXPECT_EQ(c.classify(180, 212, 222), 0);  // a slightly darker beige
  EXPECT_EQ(c.classify(200, 100, 50), 1);   // a slightly lighter blue
}

TEST(Segmentation, RoiMaskMarksOutsidePixels) {
  const ColourClassifier c(two_species());
  cv::Mat3b img(4, 4, cv::Vec3b(190, 90, 40));
  cv::Mat1b roi(4, 4, 255);
  roi(0, 0) = 0;
  const cv::Mat1b labels = c.classify(img, roi);
  EXPECT_EQ(labels(0, 0), kOutsideRoi);
  EXPECT_EQ(labels(1, 1), 1);
  const auto counts = count_labels(labels, 2);
  EXPECT_EQ(counts.roi_px, 15);
  EXPECT_EQ(counts.species_px[1], 15);
}

TEST(Segmentation, AutoProfileFindsTwoSpeciesAndBackground) {
  // background on top, two colours below, plus mild noise
  cv::Mat3b img(200, 200, cv::Vec3b(15, 15, 15));
  for (int y = 100; y < 200; ++y)
    for (int x = 0; x < 200; ++x) img(y, x) = ((x / 10 + y / 10) % 2) ? cv::Vec3b(200, 100, 40) : cv::Vec3b(215, 225, 235);
  cv::Mat noise(img.size(), CV_8SC3);
  cv::randn(noise, 0, 4);
  cv::add(img, noise, img, cv::noArray(), CV_8UC3);
  AutoProfileOptions opt;
  const auto p = auto_profile(img, cv::Mat1b(img.size(), 255), opt);
  ASSERT_EQ(p.species.size(), 2u);
  EXPECT_EQ(p.species[0].name, "blue");
  EXPECT_EQ(p.species[1].name, "white");
  const ColourClassifier c(p);
  EXPECT_EQ(c.classify(15, 15, 15), kBackground);
  EXPECT_EQ(c.classify(200, 100, 40), 0);
  EXPECT_EQ(c.classify(215, 225, 235), 1);
}

// k-means returns as many clusters as asked for whatever the image holds: a region of one
// colour, or all particles with no background, is refused instead of split in two.
TEST(Segmentation, AutoProfileRefusesARegionWithFewerColoursThanAskedFor) {
  cv::Mat noise(200, 200, CV_8SC3);
  cv::randn(noise, 0, 4);
  cv::Mat3b blue(200, 200, cv::Vec3b(200, 100, 40));
  cv::add(blue, noise, blue, cv::noArray(), CV_8UC3);
  const cv::Mat1b all(blue.size(), 255);
  try {
    auto_profile(blue, all, AutoProfileOptions{});
    FAIL() << "one colour accepted as two species and a background";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fewer distinct colours"), std::string::npos) << e.what();
  }
  // two species filling the region, no background
  cv::Mat3b two(200, 200);
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) two(y, x) = ((x / 10 + y / 10) % 2) ? cv::Vec3b(200, 100, 40) : cv::Vec3b(215, 225, 235);
  cv::add(two, noise, two, cv::noArray(), CV_8UC3);
  EXPECT_THROW(auto_profile(two, all, AutoProfileOptions{}), core::InputError);
  AutoProfileOptions one_species;  // asked for what is there, it is found
  one_species.species = 1;
  EXPECT_NO_THROW(auto_profile(two, all, one_species));
}
