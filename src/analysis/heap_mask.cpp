#include "analysis/heap_mask.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "analysis/labels.hpp"

namespace analysis {

cv::Mat1b heap_mask(const cv::Mat1b& labels, const cv::Mat1b& roi, double particle_px) {
  cv::Mat1b particles;
  cv::compare(labels, cv::Scalar(kMaxSpecies), particles, cv::CMP_LT);  // 255 where is_species
  const double scale = std::min(1.0, 4.0 / std::max(particle_px, 1.0));
  cv::Mat1b work = particles;
  if (scale < 1.0) cv::resize(particles, work, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::threshold(work, work, 40, 255, cv::THRESH_BINARY);
  const int k = std::max(3, 2 * static_cast<int>(std::ceil(particle_px * scale)) + 1);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k});
  // pad so the closing does not eat into the region at the image edges
  cv::Mat1b padded;
  cv::copyMakeBorder(work, padded, k, k, k, k, cv::BORDER_REPLICATE);
  cv::morphologyEx(padded, padded, cv::MORPH_CLOSE, kernel);
  work = padded(cv::Rect(k, k, work.cols, work.rows)).clone();

  // fill holes: whatever the outside cannot reach is inside
  cv::Mat1b outside;
  cv::copyMakeBorder(work, outside, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::floodFill(outside, cv::Point(0, 0), 128);
  cv::Mat1b filled = (outside(cv::Rect(1, 1, work.cols, work.rows)) != 128);

  // drop specks: stray particles or colour noise outside the heap
  cv::Mat labels_cc, stats, centroids;
  const int n = cv::connectedComponentsWithStats(filled, labels_cc, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int i = 1; i < n; ++i) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  cv::Mat1b kept(filled.size(), 0);
  for (int y = 0; y < filled.rows; ++y) {
    const int* cc = labels_cc.ptr<int>(y);
    auto* o = kept.ptr<std::uint8_t>(y);
    for (int x = 0; x < filled.cols; ++x)
      if (cc[x] > 0 && stats.at<int>(cc[x], cv::CC_STAT_AREA) * 50 >= largest) o[x] = 255;
  }
  cv::Mat1b mask = kept;
  if (scale < 1.0) {
    cv::resize(kept, mask, labels.size(), 0, 0, cv::INTER_LINEAR);
    cv::threshold(mask, mask, 127, 255, cv::THRESH_BINARY);
  }
  if (!roi.empty()) cv::bitwise_and(mask, roi, mask);
  return mask;
}

}  // namespace analysis
