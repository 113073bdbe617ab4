// A JPEG's half-resolution colour brought to every pixel guided by its brightness: where the
// brightness is flat it is libjpeg's own triangle upsampling (to a level), a colour edge that
// shows in brightness stays sharp where libjpeg's blurs over two pixels, and a JPEG with
// colour at every pixel reads exactly as libjpeg reads it. Odd sizes (53 x 37 px) test the
// picture's last, partly covered colour samples and MCUs.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "analysis/guided_colour.hpp"
#include "analysis/jpeg_decode.hpp"
#include "core/image_encode.hpp"

namespace {

using analysis::JpegColourUpsampling;

cv::Mat3b decode(const std::string& jpeg, JpegColourUpsampling how) {
  const std::vector<unsigned char> bytes(jpeg.begin(), jpeg.end());
  cv::Mat3b image;
  int last = 0;
  EXPECT_TRUE(analysis::decode_jpeg_rows(bytes, "test.jpg", image, [] {}, [&](int n) {
    EXPECT_GT(n, last);
    last = n;
  }, how));
  EXPECT_EQ(last, image.rows);  // every row reported, in order
  return image;
}

int largest_gap(const cv::Mat3b& a, const cv::Mat3b& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  double most = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &most);
  return int(most);
}

// colours of one brightness (BT.601 luma 128): only the colour varies, smoothly
cv::Mat3b equal_brightness(int w, int h) {
  cv::Mat3b m(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double cb = 30 * std::sin(0.21 * x + 0.1 * y), cr = 30 * std::cos(0.17 * y - 0.05 * x);
      const double r = 128 + 1.402 * cr, g = 128 - 0.344136 * cb - 0.714136 * cr, b = 128 + 1.772 * cb;
      m(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(b), cv::saturate_cast<uchar>(g), cv::saturate_cast<uchar>(r));
    }
  return m;
}

// a dark blue particle's edge against a light orange one at column `edge`, across the picture
cv::Mat3b colour_edge(int w, int h, int edge) {
  cv::Mat3b m(h, w, cv::Vec3b(40, 150, 230));
  m.colRange(edge, w).setTo(cv::Vec3b(140, 60, 30));
  return m;
}

}  // namespace

TEST(GuidedColour, WhereBrightnessIsFlatItIsLibjpegsTriangle) {
  const std::string jpeg = core::encode_image(equal_brightness(53, 37), ".jpg", 100);
  const cv::Mat3b ours = decode(jpeg, JpegColourUpsampling::guided), theirs = decode(jpeg, JpegColourUpsampling::libjpeg);
  ASSERT_EQ(ours.size(), cv::Size(53, 37));
  // (libjpeg's integer arithmetic rounds each step; its luma varies by a level or two after the
  // DCT, which moves the weights a little)
  EXPECT_LE(largest_gap(ours, theirs), 2);
}

TEST(GuidedColour, AColourEdgeThatShowsInBrightnessStaysSharp) {
  for (const int edge : {20, 21}) {  // between two colour samples, and through the middle of one
    const cv::Mat3b truth = colour_edge(53, 37, edge);
    const std::string jpeg = core::encode_image(truth, ".jpg", 100);
    const cv::Mat3b ours = decode(jpeg, JpegColourUpsampling::guided), theirs = decode(jpeg, JpegColourUpsampling::libjpeg);
    // the two columns either side of the edge
    const cv::Rect near(edge - 2, 0, 4, truth.rows);
    const int ours_gap = largest_gap(ours(near), truth(near)), theirs_gap = largest_gap(theirs(near), truth(near));
    // (measured: 1 level against libjpeg's 50-76)
    EXPECT_LE(ours_gap, 4) << "edge at " << edge;
    EXPECT_GE(theirs_gap, 30) << "edge at " << edge << ": the test's edge is not blurred by libjpeg, so shows nothing";
    EXPECT_LE(largest_gap(ours, truth), 12) << "edge at " << edge;
  }
}

TEST(GuidedColour, AJpegWithColourAtEveryPixelReadsAsLibjpegReadsIt) {
  const std::string jpeg = core::encode_image(colour_edge(53, 37, 21), ".jpg", 95, true);
  EXPECT_EQ(largest_gap(decode(jpeg, JpegColourUpsampling::guided), decode(jpeg, JpegColourUpsampling::libjpeg)), 0);
}

TEST(GuidedColour, ColourRowsNeededReachTheNextSampleBelowTheLastRow) {
  analysis::JpegPlanes p;
  p.width = 53, p.height = 37, p.across = 2, p.down = 2;
  EXPECT_EQ(analysis::colour_rows_needed(p, 0), 0);
  EXPECT_EQ(analysis::colour_rows_needed(p, 1), 1);   // row 0: samples 0 (and 0, clamped)
  EXPECT_EQ(analysis::colour_rows_needed(p, 2), 2);   // row 1: samples 0 and 1
  EXPECT_EQ(analysis::colour_rows_needed(p, 16), 9);  // row 15: samples 7 and 8
  EXPECT_EQ(analysis::colour_rows_needed(p, 37), 19); // the last row's samples, clamped to the 19
  p.down = 1;
  EXPECT_EQ(analysis::colour_rows_needed(p, 16), 16);
}
