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

// The table is filled per colour as pixels meet it, from several threads at once: every
// colour of a picture holding all 2^21 table cells, classified in parallel (in an order that
// has both threads meet new cells together), must get the label a plain nearest-reference
// search in CIELAB gives its cell's centre, and again on a second pass.
TEST(Segmentation, EveryCellFilledInParallelIsTheNearestReference) {
  ColourProfile p = two_species();
  p.species[0].colours.push_back({170, 158, 128});
  p.background.push_back({55, 55, 60});
  p.lightness_weight = 0.5;
  p.rejection_distance = 30;
  const ColourClassifier c(p);
  cv::Mat3b all(1 << 11, 1 << 10);  // one pixel per cell, rows interleaving distant colours
  for (int i = 0; i < (1 << 21); ++i) {
    const int cell = (i * 769) & ((1 << 21) - 1);  // 769 is odd: a permutation of the cells
    all(i >> 10, i & 1023) = cv::Vec3b(static_cast<std::uint8_t>((cell & 127) << 1), static_cast<std::uint8_t>(((cell >> 7) & 127) << 1),
                                       static_cast<std::uint8_t>((cell >> 14) << 1));
  }
  const cv::Mat1b first = c.classify(all, cv::Mat1b()), second = c.classify(all, cv::Mat1b());
  std::vector<std::pair<cv::Vec3f, std::uint8_t>> refs;
  for (std::size_t s = 0; s < p.species.size(); ++s)
    for (const auto& col : p.species[s].colours) refs.push_back({rgb_to_lab(col), static_cast<std::uint8_t>(s)});
  for (const auto& col : p.background) refs.push_back({rgb_to_lab(col), kBackground});
  long wrong = 0;
  for (int y = 0; y < all.rows; ++y)
    for (int x = 0; x < all.cols; ++x) {
      const cv::Vec3b px = all(y, x);
      const cv::Vec3f lab = srgb_to_lab((px[2] + 1) / 255.0, (px[1] + 1) / 255.0, (px[0] + 1) / 255.0);  // the cell's centre
      float best = 1e30f;
      std::uint8_t label = kUnclassified;
      for (const auto& [ref, l] : refs) {
        const cv::Vec3f d = lab - ref;
        const float d2 = 0.5f * d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (d2 < best) best = d2, label = l;
      }
      if (best > 900.0f) label = kUnclassified;
      wrong += first(y, x) != label || second(y, x) != label;
    }
  EXPECT_EQ(wrong, 0);
}

// CIELAB against published values for the sRGB primaries (D65; the white point OpenCV
// uses differs from the published one in the fifth digit). OpenCV's own float converter,
// which the classifier used before, is tabulated and off by up to half a unit.
TEST(Segmentation, CieLabOfTheSrgbPrimaries) {
  struct Case {
    double r, g, b;
    cv::Vec3f lab;
  };
  for (const Case& c : {Case{1, 0, 0, {53.2408f, 80.0925f, 67.2032f}}, Case{0, 1, 0, {87.7347f, -86.1827f, 83.1793f}},
                        Case{0, 0, 1, {32.2970f, 79.1875f, -107.8602f}}, Case{1, 1, 1, {100.0f, 0.0f, 0.0f}},
                        Case{0, 0, 0, {0.0f, 0.0f, 0.0f}}}) {
    const cv::Vec3f got = srgb_to_lab(c.r, c.g, c.b);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(got[j], c.lab[j], 0.02) << c.r << "," << c.g << "," << c.b << " component " << j;
  }
}

// Two species: the labels are counted by comparisons; any other label falls back to the
// histogram, with the same counts
TEST(Segmentation, LabelCountsOfTwoSpeciesAndOfOthers) {
  cv::Mat1b labels(3, 7, kBackground);
  labels(0, 0) = 0, labels(0, 1) = 0, labels(1, 0) = 1, labels(1, 1) = kUnclassified, labels(2, 6) = kOutsideRoi;
  const LabelCounts two = count_labels(labels, 2);
  EXPECT_EQ(two.species_px, (std::vector<std::int64_t>{2, 1}));
  EXPECT_EQ(two.unclassified_px, 1);
  EXPECT_EQ(two.background_px, 21 - 5);
  EXPECT_EQ(two.roi_px, 20);
  labels(2, 0) = 2;  // a third species' label, with a two-species count
  const LabelCounts other = count_labels(labels, 2);
  EXPECT_EQ(other.species_px, (std::vector<std::int64_t>{2, 1}));
  EXPECT_EQ(other.background_px, 21 - 6);
  EXPECT_EQ(other.roi_px, 20);
  EXPECT_EQ(count_labels(labels, 3).species_px, (std::vector<std::int64_t>{2, 1, 1}));
}
