// A JPEG's colour sampling and quality read from its header: files written by segheap's own
// encoder at known settings, every shared camera JPEG, and files that are not colour JPEGs.
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "analysis/jpeg_colour.hpp"
#include "core/image_encode.hpp"
#include "support/paths.hpp"

namespace {
std::filesystem::path write(const std::filesystem::path& dir, const std::string& name, const std::string& bytes) {
  const auto file = dir / name;
  std::ofstream(file, std::ios::binary) << bytes;
  return file;
}
cv::Mat3b noise_image() {
  cv::Mat3b m(48, 64);
  cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(255));
  return m;
}
}  // namespace

TEST(JpegColour, SamplingAndQualityOfFilesWrittenAtKnownSettings) {
  const auto dir = testing_support::scratch("jpeg_colour");
  const cv::Mat3b m = noise_image();
  for (int q : {20, 50, 75, 92, 95, 98, 100})
    for (bool full : {false, true}) {
      const auto c = analysis::read_jpeg_colour(write(dir, "q.jpg", core::encode_jpeg(m, q, full)));
      ASSERT_TRUE(c) << q;
      EXPECT_EQ(c->quality, q) << full;
      EXPECT_EQ(c->across, full ? 1 : 2) << q;
      EXPECT_EQ(c->down, full ? 1 : 2) << q;
      EXPECT_EQ(c->sampling(), full ? "4:4:4" : "4:2:0");
    }
}

TEST(JpegColour, WarnsForASeeThroughSpeciesOnlyWhereTheColourIsReduced) {
  using analysis::JpegColourUpsampling;
  analysis::JpegColour c;
  c.quality = 98;
  EXPECT_EQ(analysis::see_through_jpeg_warning("TAED", c, JpegColourUpsampling::guided), "");
  c.quality = 92;
  EXPECT_NE(analysis::see_through_jpeg_warning("TAED", c, JpegColourUpsampling::guided).find("at quality 92"), std::string::npos);
  c.quality = 98, c.across = c.down = 2;
  const std::string w = analysis::see_through_jpeg_warning("TAED", c, JpegColourUpsampling::libjpeg);
  EXPECT_NE(w.find("(4:2:0)"), std::string::npos) << w;
  EXPECT_NE(w.find("TAED's share"), std::string::npos) << w;
  EXPECT_EQ(w.find("guided"), std::string::npos) << w;
  // with the colour upsampled guided by the brightness, the warning says so
  const std::string g = analysis::see_through_jpeg_warning("TAED", c, JpegColourUpsampling::guided);
  EXPECT_NE(g.find("guided by the brightness"), std::string::npos) << g;
}

TEST(JpegColour, NotAColourJpegGivesNothing) {
  const auto dir = testing_support::scratch("jpeg_colour_not");
  cv::Mat1b grey(32, 32, std::uint8_t(100));
  EXPECT_FALSE(analysis::read_jpeg_colour(write(dir, "grey.jpg", core::encode_jpeg(grey, 90))));
  EXPECT_FALSE(analysis::read_jpeg_colour(write(dir, "x.png", core::encode_png(noise_image()))));
  const std::string whole = core::encode_jpeg(noise_image(), 90);
  EXPECT_FALSE(analysis::read_jpeg_colour(write(dir, "cut.jpg", whole.substr(0, 40))));  // ends inside its tables
  EXPECT_FALSE(analysis::read_jpeg_colour(dir / "missing.jpg"));
}

// camera JPEGs (the shared data): every one is read, with a sampling and a quality in range
TEST(JpegColour, CameraJpegsAreRead) {
  if (!testing_support::have_shared()) GTEST_SKIP() << "no ../shared";
  int read = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(testing_support::shared_dir() / "data")) {
    auto ext = e.path().extension().string();
    for (auto& ch : ext) ch = char(std::tolower(ch));
    if (ext != ".jpg" && ext != ".jpeg") continue;
    const auto c = analysis::read_jpeg_colour(e.path());
    if (!c) continue;  // (a grey one)
    ++read;
    EXPECT_GE(c->quality, 1) << e.path();
    EXPECT_LE(c->quality, 100) << e.path();
    EXPECT_TRUE(c->across == 1 || c->across == 2) << e.path();
    EXPECT_TRUE(c->down == 1 || c->down == 2) << e.path();
  }
  EXPECT_GT(read, 0);
}
