#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "analysis/heap_mask.hpp"
#include "analysis/labels.hpp"

using namespace analysis;

namespace {

// A heap of particles on a backing: a mound whose surface is a parabola, filled with
// particles of two species and the gaps between them, and some specks above it.
cv::Mat1b mound(cv::Size size, double particle_px) {
  cv::Mat1b labels(size, kBackground);
  cv::RNG rng(7);
  const double peak = 0.7 * size.height;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double u = (x - size.width / 2.0) / (size.width / 2.0);
      const double top = size.height - peak * (1 - u * u);
      // a grid of particles with gaps, each of one species
      const int cx = static_cast<int>(x / particle_px), cy = static_cast<int>(y / particle_px);
      const double dx = x - (cx + 0.5) * particle_px, dy = y - (cy + 0.5) * particle_px;
      if (y >= top && dx * dx + dy * dy < 0.2 * particle_px * particle_px) labels(y, x) = (cx * 7 + cy * 3) % 2;
    }
  for (int k = 0; k < 20; ++k) labels(rng.uniform(0, size.height / 4), rng.uniform(0, size.width)) = 0;
  return labels;
}

// The mask as it was first written: the particle mask resized by area, closed, filled, cleared
// of specks, resized back by bilinear interpolation and cut at half.
cv::Mat1b by_resizes(const cv::Mat1b& labels, const cv::Mat1b& roi, double particle_px) {
  cv::Mat1b particles;
  cv::compare(labels, cv::Scalar(kMaxSpecies), particles, cv::CMP_LT);
  const double scale = std::min(1.0, 4.0 / std::max(particle_px, 1.0));
  cv::Mat1b work;
  cv::resize(particles, work, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::threshold(work, work, 40, 255, cv::THRESH_BINARY);
  const int k = std::max(3, 2 * static_cast<int>(std::ceil(particle_px * scale)) + 1);
  cv::Mat1b padded;
  cv::copyMakeBorder(work, padded, k, k, k, k, cv::BORDER_REPLICATE);
  cv::morphologyEx(padded, padded, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  work = padded(cv::Rect(k, k, work.cols, work.rows)).clone();
  cv::Mat1b outside;
  cv::copyMakeBorder(work, outside, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::floodFill(outside, cv::Point(0, 0), 128);
  cv::Mat1b filled = (outside(cv::Rect(1, 1, work.cols, work.rows)) != 128);
  cv::Mat cc, stats, centroids;
  const int n = cv::connectedComponentsWithStats(filled, cc, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int i = 1; i < n; ++i) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  cv::Mat1b kept(filled.size(), 0);
  for (int y = 0; y < filled.rows; ++y)
    for (int x = 0; x < filled.cols; ++x)
      if (cc.at<int>(y, x) > 0 && stats.at<int>(cc.at<int>(y, x), cv::CC_STAT_AREA) * 50 >= largest) kept(y, x) = 255;
  cv::Mat1b mask;
  cv::resize(kept, mask, labels.size(), 0, 0, cv::INTER_LINEAR);
  cv::threshold(mask, mask, 127, 255, cv::THRESH_BINARY);
  cv::bitwise_and(mask, roi, mask);
  return mask;
}

}  // namespace

// heap_mask computes its small mask and the way back in single passes of its own; the mask is
// that of the resizes to within the rounding of a bilinear half (a few pixels of ~277,000), at
// particle sizes that are and are not a whole number of cells, with a ROI that cuts it
TEST(HeapMask, SinglePassesGiveTheMaskOfTheResizes) {
  for (const double particle_px : {19.8, 20.0, 27.3, 9.0}) {
    const cv::Size size(992, 601);
    const cv::Mat1b labels = mound(size, particle_px);
    cv::Mat1b roi(size, 255);
    roi(cv::Rect(0, 0, 40, size.height)).setTo(0);
    const cv::Mat1b got = heap_mask(labels, roi, particle_px), want = by_resizes(labels, roi, particle_px);
    const int inside = cv::countNonZero(want);
    EXPECT_GT(inside, size.area() / 4) << particle_px;
    EXPECT_LE(cv::countNonZero(got != want), 10) << particle_px << " px particles";  // measured 0-5
    EXPECT_EQ(cv::countNonZero(got(cv::Rect(0, 0, 40, size.height))), 0) << "outside the ROI";
  }
}
