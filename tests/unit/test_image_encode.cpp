// segheap's own image writers and the TIFF reader, against OpenCV's codecs (linked by the
// tests only): PNG round trips exactly, JPEG within its loss, TIFF reads as written.
#include <fstream>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "analysis/image_io.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/image_encode.hpp"
#include "support/paths.hpp"

namespace {
cv::Mat3b pattern() {
  cv::Mat3b m(37, 53);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m(y, x) = cv::Vec3b(uchar(x * 4), uchar(y * 6), uchar((x * y) % 256));
  return m;
}
}  // namespace

TEST(ImageEncode, PngRoundTripsExactlyInColourAndGrey) {
  const auto dir = testing_support::scratch("encode");
  const cv::Mat3b m = pattern();
  core::write_file_atomic(dir / "c.png", core::encode_png(m));
  EXPECT_EQ(cv::norm(analysis::load_colour_image(dir / "c.png"), m, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(cv::imread((dir / "c.png").string()), m, cv::NORM_INF), 0);  // OpenCV reads it the same
  cv::Mat1b g(20, 30);
  for (int i = 0; i < g.rows * g.cols; ++i) g(i / g.cols, i % g.cols) = uchar(i);
  core::write_file_atomic(dir / "g.png", core::encode_png(g));
  EXPECT_EQ(cv::norm(analysis::load_grey_image(dir / "g.png"), g, cv::NORM_INF), 0);
}

// A large picture is deflated in bands of rows that join into one stream: exact in every
// channel count, whatever the bands hold (noise, flat colour), and read by both decoders.
TEST(ImageEncode, PngInParallelBandsRoundTripsExactly) {
  const auto dir = testing_support::scratch("encode-bands");
  cv::Mat noise(1500, 700, CV_8UC4);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(256));
  noise.rowRange(300, 900).setTo(cv::Scalar(10, 200, 30, 255));  // long runs across bands
  for (int ch : {1, 3, 4}) {
    cv::Mat m;
    if (ch == 4) m = noise;
    else cv::cvtColor(noise, m, ch == 3 ? cv::COLOR_BGRA2BGR : cv::COLOR_BGRA2GRAY);
    const auto file = dir / ("b" + std::to_string(ch) + ".png");
    core::write_file_atomic(file, core::encode_png(m));
    EXPECT_EQ(cv::norm(cv::imread(file.string(), cv::IMREAD_UNCHANGED), m, cv::NORM_INF), 0) << ch;
    if (ch == 3) EXPECT_EQ(cv::norm(analysis::load_colour_image(file), m, cv::NORM_INF), 0);
    if (ch == 1) EXPECT_EQ(cv::norm(analysis::load_grey_image(file), m, cv::NORM_INF), 0);
  }
}

TEST(ImageEncode, JpegKeepsColoursWithinItsLoss) {
  const auto dir = testing_support::scratch("encode-jpeg");
  const cv::Mat3b flat(64, 64, cv::Vec3b(40, 90, 200));  // BGR: a flat blue stays that blue
  core::write_file_atomic(dir / "f.jpg", core::encode_jpeg(flat, 95));
  const cv::Mat3b back = analysis::load_colour_image(dir / "f.jpg");
  EXPECT_LE(cv::norm(back, flat, cv::NORM_INF), 3);
  EXPECT_THROW(core::encode_image(flat, ".bmp"), core::InputError);
  EXPECT_NO_THROW(core::encode_image(flat, ".JPG"));
}

TEST(TiffDecode, ReadsWhatOpenCvWrote) {
  const auto dir = testing_support::scratch("tiff");
  const cv::Mat3b m = pattern();
  ASSERT_TRUE(cv::imwrite((dir / "c.tif").string(), m));
  EXPECT_EQ(cv::norm(analysis::load_colour_image(dir / "c.tif"), m, cv::NORM_INF), 0);
  cv::Mat1b mask(40, 60, uchar(0));
  mask(cv::Rect(10, 5, 20, 30)).setTo(255);
  ASSERT_TRUE(cv::imwrite((dir / "m.tif").string(), mask));
  EXPECT_EQ(cv::norm(analysis::load_grey_image(dir / "m.tif"), mask, cv::NORM_INF), 0);
  // a TIFF cut short is refused with libtiff's reason, nothing printed
  const std::string bytes = [&] {
    std::ifstream in(dir / "c.tif", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  core::write_file_atomic(dir / "cut.tif", bytes.substr(0, 40));
  EXPECT_THROW(analysis::load_colour_image(dir / "cut.tif"), core::InputError);
}
