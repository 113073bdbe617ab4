// --corners auto on the shipped perspective and fronto-parallel sample photos, whose truth
// files carry the box corners: found within 2 px, and analysed like the given corners.
// Photos where no box can be found with confidence are refused.
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "analysis/box_corners.hpp"
#include "analysis/pipeline.hpp"
#include "core/error.hpp"

using namespace analysis;

namespace {
const std::filesystem::path kSamples = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "sample_images";
nlohmann::json truth(const std::string& stem) { return nlohmann::json::parse(std::ifstream(kSamples / (stem + ".truth.json"))); }
}  // namespace

class BoxCornersOnSamples : public testing::TestWithParam<const char*> {};

TEST_P(BoxCornersOnSamples, FoundWithinTwoPixelsOfTheTruth) {
  const std::string stem = GetParam();
  const cv::Mat3b image = cv::imread((kSamples / (stem + ".jpg")).string());
  ASSERT_FALSE(image.empty());
  const auto t = truth(stem);
  const auto box = find_box_corners(image);
  ASSERT_EQ(box.corners.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d want(t["corners_px"][i][0].get<double>(), t["corners_px"][i][1].get<double>());
    EXPECT_LT(cv::norm(box.corners[i] - want), 2.0) << stem << " corner " << i << ": " << box.corners[i] << " vs " << want;
  }
  for (double r : box.side_rms_px) EXPECT_LT(r, 1.0);
  EXPECT_NEAR(box.fill, 1.0, 0.03);
}

INSTANTIATE_TEST_SUITE_P(Samples, BoxCornersOnSamples,
                         testing::Values("heap-perspective", "heap-mixed", "heap-layered", "heap-uneven-light"));

TEST(BoxCorners, AnalysedLikeTheTruthCorners) {
  const auto t = truth("heap-perspective");
  AnalyseOptions o;
  o.image = kSamples / "heap-perspective.jpg";
  o.calibration.box_mm = cv::Size2d(191, 200);
  o.grid_offset_steps = 0;
  o.calibration.auto_corners = true;
  const auto found = analyse(o);
  ASSERT_TRUE(found.found_box);
  EXPECT_EQ(found.calibration.method, "corners found automatically");
  o.calibration.auto_corners = false;
  std::vector<cv::Point2d> c;
  for (const auto& p : t["corners_px"]) c.emplace_back(p[0].get<double>(), p[1].get<double>());
  o.calibration.corners = c;
  const auto given = analyse(o);
  for (std::size_t i = 0; i < given.main.stats.species.size(); ++i)
    EXPECT_NEAR(found.main.stats.species[i].cov, given.main.stats.species[i].cov, 0.01 * given.main.stats.species[i].cov);
}

TEST(BoxCorners, RefusedWhereNoBoxIsSeen) {
  const cv::Mat3b image = cv::imread((kSamples / "heap-perspective.jpg").string());
  // a plain grey picture: nothing dark or textured
  EXPECT_THROW(find_box_corners(cv::Mat3b(400, 600, cv::Vec3b(150, 150, 150))), core::InputError);
  // the photo cut through the box: the interior runs off the image on the right
  EXPECT_THROW(find_box_corners(image(cv::Rect(0, 0, image.cols * 2 / 3, image.rows)).clone()), core::InputError);
  // a dark square and a second dark blob beside it: not a quadrilateral filled by one region
  cv::Mat3b two(800, 800, cv::Vec3b(190, 186, 177));
  cv::rectangle(two, cv::Rect(100, 100, 400, 400), cv::Scalar(25, 25, 25), cv::FILLED);
  cv::circle(two, {560, 300}, 120, cv::Scalar(25, 25, 25), cv::FILLED);
  try {
    find_box_corners(two);
    ADD_FAILURE() << "found a box in two overlapping shapes";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), "--corners");
    EXPECT_NE(std::string(e.what()).find("no box interior found with confidence"), std::string::npos) << e.what();
  }
}
