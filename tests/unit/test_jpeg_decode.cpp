// segheap's own JPEG reader against OpenCV's: the same pixels on every shipped and shared
// JPEG (EXIF orientation included), and a damaged file refused where OpenCV fills in grey.
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "analysis/image_io.hpp"
#include "analysis/jpeg_decode.hpp"
#include "core/error.hpp"
#include "support/paths.hpp"

namespace {
std::vector<unsigned char> bytes_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
// heap-mixed.jpg cut off half way, its end marker put back: cut.jpg in a scratch folder
std::filesystem::path cut_jpeg(const std::string& scratch) {
  auto b = bytes_of(std::filesystem::path(SEGHEAP_SOURCE_DIR) / "sample_images" / "heap-mixed.jpg");
  b.resize(b.size() / 2);
  b.push_back(0xFF), b.push_back(0xD9);
  const auto file = testing_support::scratch(scratch) / "cut.jpg";
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
  return file;
}
std::vector<std::filesystem::path> jpegs() {
  std::vector<std::filesystem::path> out;
  std::vector<std::filesystem::path> dirs{std::filesystem::path(SEGHEAP_SOURCE_DIR) / "sample_images"};
  if (testing_support::have_shared()) dirs.push_back(testing_support::shared_dir() / "data");
  for (const auto& d : dirs)
    for (const auto& e : std::filesystem::recursive_directory_iterator(d)) {
      auto ext = e.path().extension().string();
      for (auto& c : ext) c = char(std::tolower(c));
      if (ext == ".jpg" || ext == ".jpeg") out.push_back(e.path());
    }
  return out;
}
}  // namespace

TEST(JpegDecode, SamePixelsAsOpenCVOnEveryJpegAtHand) {
  const auto files = jpegs();
  ASSERT_GE(files.size(), 6u);
  for (const auto& f : files) {
    const auto b = bytes_of(f);
    for (const bool grey : {false, true}) {
      const cv::Mat ours = analysis::decode_jpeg(b, grey, f.string());
      const cv::Mat theirs = cv::imdecode(b, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
      ASSERT_EQ(ours.size(), theirs.size()) << f;
      ASSERT_EQ(ours.type(), theirs.type()) << f;
      EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0) << f << (grey ? " grey" : " colour");
    }
  }
}

TEST(JpegDecode, AJpegCutShortWithItsEndMarkerRestoredIsRefused) {
  // OpenCV decodes this with a libjpeg warning on stderr and grey where the data stopped
  const auto file = cut_jpeg("jpeg-cut");
  ASSERT_FALSE(cv::imdecode(bytes_of(file), cv::IMREAD_COLOR).empty());  // what OpenCV would have analysed
  try {
    analysis::load_colour_image(file);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.jpg: damaged JPEG ("), std::string::npos) << e.what();
  }
}

TEST(JpegDecode, EveryExifOrientationTurnsThePixelsAsOpenCVDoes) {
  const auto plain = bytes_of(std::filesystem::path(SEGHEAP_SOURCE_DIR) / "sample_images" / "heap-mixed.jpg");
  for (unsigned char orientation = 1; orientation <= 8; ++orientation) {
    // an APP1 Exif segment right after SOI: little-endian TIFF, IFD0 with one SHORT tag 0x0112
    const std::vector<unsigned char> tiff{'I', 'I', 42, 0, 8, 0, 0, 0, 1, 0, 0x12, 0x01, 3, 0, 1, 0, 0, 0, orientation, 0, 0, 0, 0, 0, 0, 0};
    std::vector<unsigned char> app1{0xFF, 0xE1, 0, 0, 'E', 'x', 'i', 'f', 0, 0};
    app1.insert(app1.end(), tiff.begin(), tiff.end());
    app1[2] = static_cast<unsigned char>((app1.size() - 2) >> 8), app1[3] = static_cast<unsigned char>((app1.size() - 2) & 0xFF);
    std::vector<unsigned char> b(plain.begin(), plain.begin() + 2);
    b.insert(b.end(), app1.begin(), app1.end());
    b.insert(b.end(), plain.begin() + 2, plain.end());
    const cv::Mat ours = analysis::decode_jpeg(b, false, "exif.jpg"), theirs = cv::imdecode(b, cv::IMREAD_COLOR);
    ASSERT_EQ(ours.size(), theirs.size()) << int(orientation);
    EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0) << int(orientation);
    if (orientation >= 5) {
      EXPECT_EQ(ours.cols, cv::imdecode(plain, cv::IMREAD_COLOR).rows);  // turned a quarter
    }
    // the colour upsampled guided by the brightness, turned the same way: the same pixels as
    // the upright file's, moved (its differences from libjpeg's sum the same over the picture)
    const cv::Mat guided = analysis::decode_jpeg(b, false, "exif.jpg", 0, analysis::JpegColourUpsampling::guided);
    ASSERT_EQ(guided.size(), theirs.size()) << int(orientation);
    const cv::Mat upright_guided = analysis::decode_jpeg(plain, false, "plain.jpg", 0, analysis::JpegColourUpsampling::guided);
    const cv::Mat upright = analysis::decode_jpeg(plain, false, "plain.jpg");
    const double moved = cv::norm(guided, ours, cv::NORM_L1), stored = cv::norm(upright_guided, upright, cv::NORM_L1);
    EXPECT_GT(stored, 0);
    EXPECT_EQ(moved, stored) << int(orientation);
  }
}

// A preview is decoded at the coarsest DCT scale that keeps the width asked for, and holds
// the same picture as the whole image shrunk (libjpeg's scaled IDCT is an area average).
TEST(JpegDecode, APreviewIsTheCoarsestScaleWideEnoughAndTheSamePicture) {
  const auto file = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "sample_images" / "heap-mixed.jpg";
  const auto b = bytes_of(file);
  const cv::Mat whole = analysis::decode_jpeg(b, false, file.string());
  for (const int want : {whole.cols / 8, whole.cols / 8 + 1, whole.cols / 3, whole.cols - 1, whole.cols}) {
    const cv::Mat preview = analysis::decode_jpeg(b, false, file.string(), want);
    int denom = 1;
    for (int d : {8, 4, 2})
      if ((whole.cols + d - 1) / d >= want) {
        denom = d;
        break;
      }
    EXPECT_EQ(preview.cols, (whole.cols + denom - 1) / denom) << want;
    EXPECT_EQ(preview.rows, (whole.rows + denom - 1) / denom) << want;
    EXPECT_GE(preview.cols, want);
    cv::Mat shrunk;
    cv::resize(whole, shrunk, preview.size(), 0, 0, cv::INTER_AREA);
    EXPECT_LT(cv::norm(preview, shrunk, cv::NORM_L1) / double(preview.total() * 3), 4.0) << want;  // grey levels
  }
  EXPECT_EQ(cv::norm(analysis::load_colour_preview(file, 200), analysis::decode_jpeg(b, false, file.string(), 200), cv::NORM_INF), 0);
}

// A photo read as it is decoded: the rows handed out in order, the whole the same pixels as
// decode_jpeg's, and damage part way through reported by finish() after the rows before it.
TEST(IncomingImage, RowsComeInOrderAndTheWholeIsTheSameImage) {
  const auto file = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "sample_images" / "heap-mixed.jpg";
  analysis::IncomingImage in(file);
  const cv::Mat3b& img = in.image();
  const cv::Mat whole = analysis::decode_jpeg(bytes_of(file), false, file.string());
  ASSERT_EQ(img.size(), whole.size());
  for (int n : {1, img.rows / 3, img.rows}) {
    ASSERT_TRUE(in.await_rows(n));
    EXPECT_EQ(cv::norm(img.rowRange(0, n), whole.rowRange(0, n), cv::NORM_INF), 0) << n;
  }
  EXPECT_EQ(cv::norm(in.finish(), whole, cv::NORM_INF), 0);
}

TEST(IncomingImage, DamageHalfWayIsReportedByFinish) {
  const auto file = cut_jpeg("incoming-cut");
  analysis::IncomingImage in(file);
  EXPECT_FALSE(in.await_rows(in.image().rows));  // stops short, does not hang
  try {
    in.finish();
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.jpg: damaged JPEG ("), std::string::npos) << e.what();
  }
}

TEST(IncomingImage, APngIsWholeAtOnce) {
  const auto file = testing_support::scratch("incoming-png") / "p.png";
  cv::Mat3b img(30, 40, cv::Vec3b(10, 200, 30));
  ASSERT_TRUE(cv::imwrite(file.string(), img));
  analysis::IncomingImage in(file);
  EXPECT_TRUE(in.await_rows(30));
  EXPECT_EQ(cv::norm(in.finish(), img, cv::NORM_INF), 0);
}
