// The shipped sample photos (sample_images/) analysed against their ground truth.
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <tuple>
#include <nlohmann/json.hpp>

#include "analysis/pipeline.hpp"

using namespace analysis;

namespace {

struct SampleCheck {
  double worst_bin_error = 0;
  double matched_share = 0;
  std::vector<double> cov, truth_cov;
  Repose repose;
  double truth_angle = 0;
};

SampleCheck check(const std::string& name, UnmixMode unmix = UnmixMode::Off) {
  const auto dir = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "sample_images";
  std::ifstream in(dir / (name + ".truth.json"));
  const auto truth = nlohmann::json::parse(in);
  AnalyseOptions o;
  o.image = dir / (name + ".jpg");
  std::vector<cv::Point2d> corners;
  for (const auto& c : truth["corners_px"]) corners.emplace_back(c[0].get<double>(), c[1].get<double>());
  o.calibration.corners = corners;
  o.calibration.box_mm = cv::Size2d(truth["box_mm"][0].get<double>(), truth["box_mm"][1].get<double>());
  o.bin_mm = truth["bin_mm"].get<double>();
  o.unmix = unmix;
  const auto r = analyse(o);
  std::map<std::pair<int, int>, double> measured;
  for (std::size_t u = 0; u < r.main.stats.used.size(); ++u) {
    const auto& b = r.main.counts[r.main.stats.used[u]];
    measured[{b.col, b.row}] = r.main.stats.fraction[1][u];
  }
  SampleCheck c;
  int matched = 0;
  for (const auto& b : truth["bins"]) {
    auto it = measured.find({b["col"].get<int>(), b["row"].get<int>()});
    if (it == measured.end()) continue;
    ++matched;
    c.worst_bin_error = std::max(c.worst_bin_error, std::abs(it->second - b["fractions"][1].get<double>()));
  }
  c.matched_share = double(matched) / double(truth["bins"].size());
  // the truth lists its species in its own order
  for (std::size_t i = 0; i < 2; ++i) {
    c.cov.push_back(r.main.stats.species[i].cov);
    for (const auto& s : truth["species"])
      if (s["name"] == r.profile.species[i].name) c.truth_cov.push_back(s["cov"].get<double>());
  }
  c.repose = r.repose;
  if (truth.contains("angle_of_repose_deg")) c.truth_angle = truth["angle_of_repose_deg"].get<double>();
  return c;
}

}  // namespace

class Samples : public ::testing::TestWithParam<std::string> {};

// Photo faults (light gradient, shading, noise, JPEG chroma subsampling, resampling) cost
// a few percent per bin; the bounds below are what the pipeline must hold on all samples.
TEST_P(Samples, BinsAndCovMatchTheTruth) {
  const auto c = check(GetParam());
  EXPECT_GE(c.matched_share, 0.97);
  EXPECT_LT(c.worst_bin_error, 0.05);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(c.cov[i], c.truth_cov[i], 0.12 * c.truth_cov[i]) << "species " << i;
  ASSERT_TRUE(c.repose.left && c.repose.right);
  EXPECT_NEAR(c.repose.left->angle_deg, c.truth_angle, 1.5);
  EXPECT_NEAR(c.repose.right->angle_deg, c.truth_angle, 1.5);
}

INSTANTIATE_TEST_SUITE_P(SampleImages, Samples,
                         ::testing::Values("heap-uneven-light", "heap-perspective", "heap-layered", "heap-mixed"));

// --unmix on the same samples: every CoV at least as near the truth as without it, and within
// 5 % (measured 1-3 %, against 2-10 % without)
TEST_P(Samples, UnmixedCovIsNearerTheTruth) {
  const auto plain = check(GetParam()), unmixed = check(GetParam(), UnmixMode::Labels);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LE(std::abs(unmixed.cov[i] - unmixed.truth_cov[i]), std::abs(plain.cov[i] - plain.truth_cov[i]) + 1e-4)
        << "species " << i;
    EXPECT_NEAR(unmixed.cov[i], unmixed.truth_cov[i], 0.05 * unmixed.truth_cov[i]) << "species " << i;
  }
}

// The photo-style renders, whose particles' rims are lost where the species touch: the CoV
// read without --unmix is 15-35 % above the truth, with it 3-13 % (measured: the demo heap
// 0.222 / 0.222 against 0.213 / 0.215, the test heap 0.074 / 0.083 against 0.065 / 0.075)
TEST(SamplePhotoRenders, UnmixBringsTheCovNearTheTruth) {
  for (const auto& [name, plain_above, unmixed_within] :
       {std::tuple{"render-demo-photo", 0.12, 0.06}, std::tuple{"render-heap-photo", 0.25, 0.15}}) {
    const auto plain = check(name), unmixed = check(name, UnmixMode::Labels);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_GT(plain.cov[i], (1 + plain_above) * plain.truth_cov[i]) << name << ", species " << i;
      EXPECT_NEAR(unmixed.cov[i], unmixed.truth_cov[i], unmixed_within * unmixed.truth_cov[i]) << name << ", species " << i;
    }
  }
}

// --unmix shares on the same renders: the slivers that the labels lose count by their shares
// (measured: the test heap 0.068 / 0.076 against 0.065 / 0.075, +4.7 % / +2.2 %; the demo heap
// 0.215 / 0.214 against 0.213 / 0.215, +1.1 % / -0.6 %)
TEST(SamplePhotoRenders, SharesBringTheCovWithinAFewPercentOfTheTruth) {
  for (const auto& [name, within] : {std::pair{"render-demo-photo", 0.04}, std::pair{"render-heap-photo", 0.06}}) {
    const auto shares = check(name, UnmixMode::Shares);
    for (std::size_t i = 0; i < 2; ++i)
      EXPECT_NEAR(shares.cov[i], shares.truth_cov[i], within * shares.truth_cov[i]) << name << ", species " << i;
  }
}
