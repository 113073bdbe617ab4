#include <algorithm>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "analysis/calibration.hpp"
#include "core/error.hpp"

using namespace analysis;

TEST(Calibration, MmPerPxDefaultsToImageBottomLeft) {
  CalibrationRequest r;
  r.mm_per_px = 0.5;
  const auto c = calibrate(cv::Mat3b(40, 60, cv::Vec3b(0, 0, 0)), r);
  EXPECT_EQ(c.calibration.method, "mm-per-px");
  EXPECT_EQ(c.calibration.origin_px, cv::Point2d(0, 40));
  EXPECT_EQ(cv::countNonZero(c.roi), 40 * 60);
}

TEST(Calibration, CornersRectifyAWarpedImageBack) {
  // a 100 x 50 mm box at 1 px/mm with a pattern, seen through a homography
  cv::Mat3b flat(50, 100, cv::Vec3b(0, 0, 0));
  for (int y = 0; y < 50; ++y)
    for (int x = 0; x < 100; ++x)
      if ((x / 10 + y / 10) % 2) flat(y, x) = cv::Vec3b(255, 255, 255);
  cv::Mat3b canvas(200, 300, cv::Vec3b(0, 0, 128));
  const std::vector<cv::Point2f> src = {{0, 50}, {100, 50}, {100, 0}, {0, 0}};
  const std::vector<cv::Point2f> dst = {{40, 170}, {270, 180}, {250, 30}, {60, 50}};
  cv::warpPerspective(flat, canvas, cv::getPerspectiveTransform(src, dst), canvas.size(), cv::INTER_LINEAR,
                      cv::BORDER_TRANSPARENT);
  CalibrationRequest r;
  r.corners = std::vector<cv::Point2d>(dst.begin(), dst.end());
  r.box_mm = cv::Size2d(100, 50);
  r.mm_per_px = 1.0;
  const auto c = calibrate(canvas, r);
  ASSERT_EQ(c.image.size(), cv::Size(100, 50));
  EXPECT_EQ(c.calibration.origin_px, cv::Point2d(0, 50));
  // every checker cell (away from its edges) comes back with its colour
  int wrong = 0;
  for (int y = 0; y < 50; ++y)
    for (int x = 0; x < 100; ++x) {
      if (x % 10 < 2 || x % 10 > 7 || y % 10 < 2 || y % 10 > 7) continue;
      const bool white = (x / 10 + y / 10) % 2;
      wrong += white != (c.image(y, x)[0] > 128);
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(cv::countNonZero(c.roi), 100 * 50 * 95 / 100);
}

TEST(Calibration, CornersOutsideTheImageAreRefused) {
  CalibrationRequest r;
  r.corners = std::vector<cv::Point2d>{{0, 10}, {10, 10}, {10, 0}, {0, -3}};
  r.box_mm = cv::Size2d(10, 10);
  try {
    calibrate(cv::Mat3b(20, 20), r);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), "--corners");
    EXPECT_NE(std::string(e.what()).find("outside"), std::string::npos);
  }
}

TEST(Calibration, NeedsSomeCalibration) {
  EXPECT_THROW(calibrate(cv::Mat3b(20, 20), CalibrationRequest{}), core::InputError);
  CalibrationRequest r;
  r.corners = std::vector<cv::Point2d>{{0, 10}, {10, 10}, {10, 0}, {0, 0}};
  EXPECT_THROW(calibrate(cv::Mat3b(20, 20), r), core::InputError);  // no --box-mm
}

TEST(Calibration, RoiParsing) {
  const Roi c = parse_roi("circle:50,40,10");
  EXPECT_EQ(c.polygon.size(), 360u);
  EXPECT_NEAR(c.polygon[0].x, 60, 1e-12);
  const Roi p = parse_roi("polygon:0,0;10,0;10,10");
  EXPECT_EQ(p.polygon.size(), 3u);
  EXPECT_THROW(parse_roi("square:1,2"), core::InputError);
  EXPECT_THROW(parse_roi("circle:1,2"), core::InputError);
  EXPECT_THROW(parse_roi("polygon:0,0;1,1"), core::InputError);
  CalibrationRequest r;
  r.mm_per_px = 1;
  r.roi = parse_roi("circle:10,10,5");
  const auto cal = calibrate(cv::Mat3b(20, 20), r);
  EXPECT_NEAR(cv::countNonZero(cal.roi), M_PI * 25, 4);  // pixel centres inside: no boundary bias
}

// The rectification runs in bands, each once the input rows it reads are in: the same pixels
// whether it waited for rows or had the whole image, and it asks for rows in order, never for
// more than the image has.
TEST(Calibration, RectifiedBandByBandAsRowsArriveGivesTheSameImage) {
  cv::Mat3b photo(700, 500);
  cv::randu(photo, cv::Scalar::all(0), cv::Scalar::all(255));
  CalibrationRequest r;
  r.corners = std::vector<cv::Point2d>{{40, 650}, {470, 600}, {430, 60}, {70, 30}};
  r.box_mm = cv::Size2d(100, 130);
  const cv::Mat3b whole = calibrate(photo, r).image;
  std::vector<int> asked;
  r.await_rows = [&](int n) {
    asked.push_back(n);
    return true;
  };
  const cv::Mat3b banded = calibrate(photo, r).image;
  EXPECT_EQ(cv::norm(whole, banded, cv::NORM_INF), 0);
  // and the bands are the one warp of the whole cut up: at most a grey level apart where a
  // coordinate rounds the other way
  r.await_rows = nullptr;
  const auto c = calibrate(photo, r);
  cv::Mat3b one;
  cv::warpPerspective(photo, one, cv::Mat(*c.calibration.homography), banded.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::Mat diff;
  cv::absdiff(one, banded, diff);
  EXPECT_LE(cv::norm(diff, cv::NORM_INF), 1);
  EXPECT_LT(cv::countNonZero(diff.reshape(1)), int(diff.total() * 3 / 1000));
  ASSERT_GE(asked.size(), 2u);
  EXPECT_TRUE(std::is_sorted(asked.begin(), asked.end()));
  EXPECT_LT(asked.front(), photo.rows);  // the first band did not wait for the whole photo
  EXPECT_LE(asked.back(), photo.rows);
}
