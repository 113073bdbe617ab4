// Real third-party photos from ../shared/data (see its README). Skipped where ../shared is absent.
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

#include "analysis/labels.hpp"
#include "analysis/pipeline.hpp"
#include "support/paths.hpp"

using namespace analysis;

namespace {

std::filesystem::path photos() { return testing_support::shared_dir() / "data" / "photos"; }

#define REQUIRE_SHARED()                                                                   \
  if (!testing_support::have_shared()) GTEST_SKIP() << "../shared/data is absent: real-photo tests skipped"

// The drum photos: one layer of ~24 px discs inside a circular rim; the scale is nominal
// (0.25 mm/px makes the discs 6 mm), bins of 15 mm hold ~6 discs a side.
AnalyseOptions drum(const std::string& frame) {
  AnalyseOptions o;
  o.image = photos() / ("drum_blue_white_" + frame + ".jpg");
  o.calibration.mm_per_px = 0.25;
  o.calibration.roi = parse_roi("circle:320,322,310");
  o.profile = "auto";
  o.diameter_mm = 6.0;
  o.bin_mm = 15;
  o.min_coverage = 0.8;
  return o;
}

std::size_t species_index(const AnalysisResult& r, const std::string& name) {
  for (std::size_t i = 0; i < r.profile.species.size(); ++i)
    if (r.profile.species[i].name == name) return i;
  ADD_FAILURE() << "no species named " << name;
  return 0;
}

// Share of YOLO-labelled discs whose central 5 x 5 pixels are mostly `species`.
double labelled_share(const AnalysisResult& r, const std::filesystem::path& label_file, std::uint8_t species,
                      int* n_boxes) {
  std::ifstream in(label_file);
  std::string line;
  int boxes = 0, hits = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    int cls;
    double cx, cy, w, h;
    if (!(s >> cls >> cx >> cy >> w >> h)) continue;
    ++boxes;
    const int x = int(cx * r.labels.cols), y = int(cy * r.labels.rows);
    int votes = 0;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx)
        votes += r.labels(std::clamp(y + dy, 0, r.labels.rows - 1), std::clamp(x + dx, 0, r.labels.cols - 1)) == species;
    hits += votes > 12;
  }
  *n_boxes = boxes;
  return boxes ? double(hits) / boxes : 0.0;
}

}  // namespace

TEST(RealPhotos, DrumLabelledBlueDiscsAreClassifiedBlue) {
  REQUIRE_SHARED();
  for (const std::string frame : {"f0002", "f0097"}) {
    const auto r = analyse(drum(frame));
    const auto blue = static_cast<std::uint8_t>(species_index(r, "blue"));
    int boxes = 0;
    const double share = labelled_share(r, photos() / "labels" / ("drum_blue_white_" + frame + "_BLUE_yolo.txt"), blue, &boxes);
    EXPECT_GE(boxes, 120) << frame;
    EXPECT_GE(share, 0.9) << frame << ": only " << share << " of the labelled blue discs were classified blue";
  }
}

TEST(RealPhotos, DrumSegregatedFrameHasTheHigherCov) {
  REQUIRE_SHARED();
  const auto seg = analyse(drum("f0002"));
  const auto mix = analyse(drum("f0097"));
  const auto b1 = species_index(seg, "blue"), b2 = species_index(mix, "blue");
  EXPECT_GT(seg.main.stats.species[b1].cov, 1.3 * mix.main.stats.species[b2].cov);
  // both frames hold about as many blue as white discs; blue discs cover a little more area
  EXPECT_NEAR(seg.main.stats.species[b1].fraction, 0.5, 0.08);
  EXPECT_NEAR(mix.main.stats.species[b2].fraction, 0.5, 0.08);
}

// --unmix on real photos (blue and white discs, JPEG), by labels and by shares: the labelled
// blue discs stay blue, about half the area is blue, and the segregated frame keeps the
// higher CoV
TEST(RealPhotos, DrumUnmixedKeepsTheDiscsAndTheOrder) {
  REQUIRE_SHARED();
  for (const UnmixMode mode : {UnmixMode::Labels, UnmixMode::Shares}) {
    std::vector<double> cov;
    for (const std::string frame : {"f0002", "f0097"}) {
      AnalyseOptions o = drum(frame);
      o.unmix = mode;
      const auto r = analyse(o);
      ASSERT_TRUE(r.unmix);
      EXPECT_GT(r.unmix->relabelled_px, 0) << frame;
      if (mode == UnmixMode::Shares) {
        EXPECT_GT(r.unmix->shared_px, r.heap_px / 2) << frame;
      }
      const auto blue = static_cast<std::uint8_t>(species_index(r, "blue"));
      int boxes = 0;
      const double share = labelled_share(r, photos() / "labels" / ("drum_blue_white_" + frame + "_BLUE_yolo.txt"), blue, &boxes);
      EXPECT_GE(share, 0.9) << frame;
      EXPECT_NEAR(r.main.stats.species[blue].fraction, 0.5, 0.08) << frame << ", " << to_string(mode);
      cov.push_back(r.main.stats.species[blue].cov);
    }
    std::printf("drum, --unmix %s: blue CoV %.4f (segregated) / %.4f (mixed)\n", to_string(mode), cov[0], cov[1]);
    EXPECT_GT(cov[0], 1.3 * cov[1]) << to_string(mode);
  }
}

// The camera JPEGs' colour upsampled guided by their brightness (analyse --jpeg-colour guided):
// the same discs, the same area shares, CoVs within a few per cent of libjpeg's (it moves
// colour at edges only) and the segregated frame still the more segregated
TEST(RealPhotos, DrumWithItsColourUpsampledGuidedKeepsTheDiscsAndTheOrder) {
  REQUIRE_SHARED();
  std::vector<double> cov;
  for (const std::string frame : {"f0002", "f0097"}) {
    AnalyseOptions o = drum(frame);
    o.unmix = UnmixMode::Shares;
    const auto plain = analyse(o);
    o.jpeg_colour = analysis::JpegColourUpsampling::guided;
    const auto r = analyse(o);
    ASSERT_TRUE(r.jpeg_colour) << frame;  // a 4:2:0 camera JPEG
    EXPECT_EQ(r.jpeg_upsampling, analysis::JpegColourUpsampling::guided);
    const auto blue = static_cast<std::uint8_t>(species_index(r, "blue"));
    int boxes = 0;
    EXPECT_GE(labelled_share(r, photos() / "labels" / ("drum_blue_white_" + frame + "_BLUE_yolo.txt"), blue, &boxes), 0.9) << frame;
    EXPECT_NEAR(r.main.stats.species[blue].fraction, 0.5, 0.08) << frame;
    const double before = plain.main.stats.species[static_cast<std::uint8_t>(species_index(plain, "blue"))].cov;
    EXPECT_NEAR(r.main.stats.species[blue].cov, before, 0.05 * before) << frame;
    std::printf("drum %s, --unmix shares: blue CoV %.4f guided, %.4f libjpeg\n", frame.c_str(), r.main.stats.species[blue].cov, before);
    cov.push_back(r.main.stats.species[blue].cov);
  }
  EXPECT_GT(cov[0], 1.3 * cov[1]);
}

TEST(RealPhotos, OatsRaisinsMasksGiveThePublishedAreaFraction) {
  REQUIRE_SHARED();
  AnalyseOptions o;
  o.species_masks = {{"raisins", photos() / "masks" / "oats_raisins_t3_ch1_raisins_bin.tif"},
                     {"oats", photos() / "masks" / "oats_raisins_t3_ch2_oats_bin.tif"}};
  o.mask_foreground_white = false;  // the authors' masks draw objects black (an inverted palette)
  o.calibration.mm_per_px = 1.0;
  o.bin_mm = 1663;       // one bin over the whole image: the stats stage on all pixels
  o.min_coverage = 0.5;
  const auto r = analyse(o);
  EXPECT_EQ(r.label_counts.species_px[0], 264976);
  // the two masks overlap on 3,333 pixels, which go to the first mask (raisins)
  EXPECT_EQ(r.label_counts.species_px[1], 1806445 - 3333);
  ASSERT_EQ(r.main.stats.used.size(), 1u);
  EXPECT_NEAR(r.main.stats.species[0].fraction, 0.128, 0.0005);
  // and with ordinary bins the raisins' CoV is well defined and far above a random mixture's
  o.bin_mm = 100;
  o.min_coverage = 0.9;
  o.diameter_mm = 60;
  const auto binned = analyse(o);
  EXPECT_GT(binned.main.stats.used.size(), 100u);
  ASSERT_TRUE(binned.main.baseline);
  EXPECT_GT(binned.main.stats.species[0].cov, binned.main.baseline->species[0].cov);
}
