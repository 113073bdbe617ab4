// segheap's own PNG reader against OpenCV's: the same pixels for every kind of PNG (grey of
// 1, 8 and 16 bits, grey + alpha, colour of 8 and 16 bits, colour + alpha, palette, interlaced)
// and every shipped and shared PNG; libpng's warnings returned, not printed.
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <zlib.h>

#include "analysis/png_decode.hpp"
#include "core/error.hpp"
#include "support/paths.hpp"

namespace {
std::vector<unsigned char> bytes_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void expect_same_as_opencv(const std::vector<unsigned char>& png, const std::string& what) {
  for (const bool grey : {false, true}) {
    const cv::Mat ours = analysis::decode_png(png, grey, what).image;
    const cv::Mat theirs = cv::imdecode(png, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    ASSERT_EQ(ours.size(), theirs.size()) << what;
    ASSERT_EQ(ours.type(), theirs.type()) << what;
    // colour: the same bytes; grey from colour: OpenCV's libpng conversion and cvtColor may
    // round one level apart
    EXPECT_LE(cv::norm(ours, theirs, cv::NORM_INF), grey ? 1.0 : 0.0) << what << (grey ? " (grey)" : " (colour)");
  }
}
}  // namespace

TEST(PngDecode, EveryKindOfPngDecodesAsOpenCvDecodesIt) {
  cv::RNG rng(3);
  cv::Mat bgr(37, 53, CV_8UC3), bgra(37, 53, CV_8UC4), g(37, 53, CV_8UC1), g16(37, 53, CV_16UC1), c16(37, 53, CV_16UC3);
  for (cv::Mat* m : {&bgr, &bgra, &g, &g16, &c16}) rng.fill(*m, cv::RNG::UNIFORM, 0, m->depth() == CV_16U ? 65535 : 255);
  cv::Mat binary = g > 128;  // written as 1-bit grey with IMWRITE_PNG_BILEVEL
  struct Case {
    std::string name;
    cv::Mat image;
    std::vector<int> params;
  };
  for (const Case& c : {Case{"bgr", bgr, {}}, Case{"bgra", bgra, {}}, Case{"grey", g, {}}, Case{"grey16", g16, {}},
                        Case{"colour16", c16, {}}, Case{"1-bit", binary, {cv::IMWRITE_PNG_BILEVEL, 1}}}) {
    std::vector<unsigned char> png;
    ASSERT_TRUE(cv::imencode(".png", c.image, png, c.params)) << c.name;
    expect_same_as_opencv(png, c.name);
  }
  // a palette image with a transparent entry and an interlaced one, byte by byte
  // (3 x 2 px: palette red, green, blue; index 1 transparent)
  auto chunk = [](const std::string& kind, const std::string& data) {
    std::string c = kind + data;
    const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(c.data()), uInt(c.size()));
    auto be = [](std::uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
    return be(std::uint32_t(data.size())) + c + be(std::uint32_t(crc));
  };
  auto ihdr = [](int w, int h, int depth, int type, int interlace) {
    auto be = [](std::uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
    return be(w) + be(h) + std::string{char(depth), char(type), 0, 0, char(interlace)};
  };
  auto zip = [](const std::string& raw) {
    uLongf n = compressBound(uLong(raw.size()));
    std::string out(n, '\0');
    compress(reinterpret_cast<Bytef*>(out.data()), &n, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()));
    out.resize(n);
    return out;
  };
  const std::string sig = "\x89PNG\r\n\x1a\n";
  const std::string raw = std::string("\0\0\1\2", 4) + std::string("\0\2\1\0", 4);
  const std::string palette = sig + chunk("IHDR", ihdr(3, 2, 8, 3, 0)) + chunk("PLTE", std::string("\xff\0\0\0\xff\0\0\0\xff", 9)) +
                              chunk("tRNS", std::string("\xff\0", 2)) + chunk("IDAT", zip(raw)) + chunk("IEND", "");
  expect_same_as_opencv(std::vector<unsigned char>(palette.begin(), palette.end()), "palette");
  const auto decoded = analysis::decode_png(std::vector<unsigned char>(palette.begin(), palette.end()), false, "palette");
  EXPECT_NEAR(decoded.transparent_share, 2.0 / 6.0, 1e-12);  // two pixels of index 1
  // OpenCV writes no interlaced PNG: Adam7 of a 1 x 1 image is one pass of one pixel
  const std::string adam7 = sig + chunk("IHDR", ihdr(1, 1, 8, 2, 1)) + chunk("IDAT", zip(std::string("\0\x10\x20\x30", 4))) + chunk("IEND", "");
  expect_same_as_opencv(std::vector<unsigned char>(adam7.begin(), adam7.end()), "interlaced");
  // grey + alpha (OpenCV writes none): 3 x 2 px, the second column transparent
  const std::string ga_raw = std::string("\0\x10\xff\x20\0\x30\xff", 7) + std::string("\0\x40\xff\x50\0\x60\xff", 7);
  const std::string ga = sig + chunk("IHDR", ihdr(3, 2, 8, 4, 0)) + chunk("IDAT", zip(ga_raw)) + chunk("IEND", "");
  expect_same_as_opencv(std::vector<unsigned char>(ga.begin(), ga.end()), "grey+alpha");
  EXPECT_NEAR(analysis::decode_png(std::vector<unsigned char>(ga.begin(), ga.end()), false, "ga").transparent_share, 2.0 / 6.0, 1e-12);
  // a damaged ancillary chunk: the pixels, and libpng's warning returned
  std::string text_with_bad_crc = chunk("tEXt", std::string("ab\0cd", 5));
  text_with_bad_crc.back() ^= 0x55;
  const std::string bad_text = sig + chunk("IHDR", ihdr(3, 2, 8, 3, 0)) + chunk("PLTE", std::string("\xff\0\0\0\xff\0\0\0\xff", 9)) +
                               text_with_bad_crc + chunk("IDAT", zip(raw)) + chunk("IEND", "");
  testing::internal::CaptureStderr();
  const auto warned = analysis::decode_png(std::vector<unsigned char>(bad_text.begin(), bad_text.end()), false, "text");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  ASSERT_EQ(warned.warnings.size(), 1u);
  EXPECT_NE(warned.warnings[0].find("PNG: tEXt: CRC error"), std::string::npos) << warned.warnings[0];
  // damage to the pixels is an error
  const std::string cut = sig + chunk("IHDR", ihdr(3, 2, 8, 3, 0)) + chunk("PLTE", std::string("\xff\0\0\0\xff\0\0\0\xff", 9)) +
                          chunk("IDAT", zip(raw).substr(0, 4)) + chunk("IEND", "");
  EXPECT_THROW(analysis::decode_png(std::vector<unsigned char>(cut.begin(), cut.end()), false, "cut"), core::InputError);
}

TEST(PngDecode, EveryShippedAndSharedPngDecodesAsOpenCvDecodesIt) {
  std::vector<std::filesystem::path> dirs{std::filesystem::path(SEGHEAP_SOURCE_DIR) / "sample_images",
                                          std::filesystem::path(SEGHEAP_SOURCE_DIR) / "tests"};
  if (testing_support::have_shared()) dirs.push_back(testing_support::shared_dir() / "data");
  int n = 0;
  for (const auto& d : dirs)
    for (const auto& e : std::filesystem::recursive_directory_iterator(d))
      if (e.path().extension() == ".png") expect_same_as_opencv(bytes_of(e.path()), e.path().string()), ++n;
  EXPECT_GT(n, 0);
}
