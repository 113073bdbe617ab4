// Images whose answer is known exactly, through the whole `analyse` pipeline.
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "analysis/pipeline.hpp"
#include <nlohmann/json.hpp>
#include "report/analysis_report.hpp"
#include "support/paths.hpp"
#include "synth/synthetic_heap.hpp"

using namespace analysis;

namespace {

const cv::Vec3b kA(190, 220, 230), kB(190, 90, 40);  // BGR

std::filesystem::path write_profile(const std::filesystem::path& dir) {
  const auto p = dir / "ab.toml";
  std::ofstream(p) << "name = \"ab\"\nrejection_distance = 20\n"
                      "[[species]]\nname = \"A\"\ncolour = [230, 220, 190]\ndiameter_mm = 1.0\n"
                      "[[species]]\nname = \"B\"\ncolour = [40, 90, 190]\ndiameter_mm = 1.0\n"
                      "[background]\ncolour = [20, 20, 20]\n";
  return p;
}

// 10 x 6 bins of 10 x 10 px at 1 mm/px; bin k holds n_k pixels of B (the first n_k in raster
// order), the rest A. Returns the n_k in bin order (row 0 = bottom).
std::vector<int> prescribed_image(cv::Mat3b& img, int px_per_mm, bool only_a = false) {
  const int b = 10 * px_per_mm;
  img.create(6 * b, 10 * b);
  std::vector<int> n;
  for (int row = 0; row < 6; ++row)
    for (int col = 0; col < 10; ++col) {
      const int k = row * 10 + col;
      const int nb = only_a ? 0 : ((k * 37) % 101) * b * b / 100;
      n.push_back(nb);
      int i = 0;
      for (int y = img.rows - (row + 1) * b; y < img.rows - row * b; ++y)
        for (int x = col * b; x < (col + 1) * b; ++x) img(y, x) = (i++ < nb) ? kB : kA;
    }
  return n;
}

}  // namespace

TEST(ExactImages, PrescribedBinFractionsGiveTheExactCov) {
  const auto dir = testing_support::scratch("exact");
  cv::Mat3b img;
  const auto nb = prescribed_image(img, 1);
  cv::imwrite((dir / "exact.png").string(), img);
  AnalyseOptions o;
  o.image = dir / "exact.png";
  o.profile = write_profile(dir).string();
  o.calibration.mm_per_px = 1.0;
  const auto r = analyse(o);
  ASSERT_EQ(r.main.stats.used.size(), 60u);
  // the expected CoV of B by the paper's equations, from the prescribed counts
  double mean = 0, ss = 0;
  for (int v : nb) mean += v / 100.0;
  mean /= 60;
  for (int v : nb) ss += (v / 100.0 - mean) * (v / 100.0 - mean);
  const double cov = std::sqrt(ss / 60) / mean;
  EXPECT_NEAR(r.main.stats.species[1].cov, cov, 1e-12);
  EXPECT_NEAR(r.main.stats.species[1].mean, mean, 1e-12);
  for (std::size_t k = 0; k < 60; ++k) {
    const auto& b = r.main.counts[r.main.stats.used[k]];
    EXPECT_EQ(b.species_px[1], nb[b.row * 10 + b.col]);
  }
}

TEST(ExactImages, OneSpeciesOnlyHasZeroCov) {
  const auto dir = testing_support::scratch("one");
  cv::Mat3b img;
  prescribed_image(img, 1, true);
  cv::imwrite((dir / "one.png").string(), img);
  AnalyseOptions o;
  o.image = dir / "one.png";
  o.profile = write_profile(dir).string();
  o.calibration.mm_per_px = 1.0;
  const auto r = analyse(o);
  EXPECT_EQ(r.main.stats.species[0].cov, 0.0);
  EXPECT_EQ(r.main.stats.species[0].mean, 1.0);
  EXPECT_EQ(r.main.stats.species[1].fraction, 0.0);
  EXPECT_TRUE(std::isnan(r.main.stats.species[1].cov));  // undefined, not 0 (result.json: null)
  // B's CoV of 0 is not an answer: said in result.json and on the terminal
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("species B is in no bin: its CoV is undefined (written as null)"), std::string::npos) << r.warnings[0];
}

TEST(ExactImages, PerspectiveWarpedImageRectifiesToTheSameBins) {
  const auto dir = testing_support::scratch("warp");
  cv::Mat3b flat;
  const auto nb = prescribed_image(flat, 4);  // 100 x 60 mm at 4 px/mm
  cv::Mat3b canvas(500, 640, cv::Vec3b(20, 20, 20));
  const std::vector<cv::Point2f> src = {{0, 240}, {400, 240}, {400, 0}, {0, 0}};
  const std::vector<cv::Point2f> dst = {{60, 430}, {600, 470}, {560, 40}, {90, 90}};
  cv::warpPerspective(flat, canvas, cv::getPerspectiveTransform(src, dst), canvas.size(), cv::INTER_NEAREST,
                      cv::BORDER_TRANSPARENT);
  cv::imwrite((dir / "warped.png").string(), canvas);
  AnalyseOptions o;
  o.image = dir / "warped.png";
  o.profile = write_profile(dir).string();
  o.calibration.corners = std::vector<cv::Point2d>(dst.begin(), dst.end());
  o.calibration.box_mm = cv::Size2d(100, 60);
  const auto r = analyse(o);
  ASSERT_EQ(r.main.stats.used.size(), 60u);
  double worst = 0;
  for (std::size_t k = 0; k < 60; ++k) {
    const auto& b = r.main.counts[r.main.stats.used[k]];
    const double expected = nb[b.row * 10 + b.col] / 1600.0;
    worst = std::max(worst, std::abs(r.main.stats.fraction[1][k] - expected));
  }
  // resampling moves only the pixels along the B/A boundary inside each bin
  EXPECT_LT(worst, 0.02);
}

TEST(ExactImages, RandomDiscMixtureSitsOnTheBaseline) {
  const auto dir = testing_support::scratch("random");
  synth::HeapPhotoSpec s;
  s.segregation = synth::Segregation::Mixed;
  s.px_per_mm = 8;
  s.seed = 11;
  const auto photo = synth::make_heap_photo(s);
  cv::imwrite((dir / "mixed.png").string(), photo.image);
  std::ofstream(dir / "p.toml") << synth::profile_for(s).to_toml();
  AnalyseOptions o;
  o.image = dir / "mixed.png";
  o.profile = (dir / "p.toml").string();
  o.calibration.corners = photo.corners;
  o.calibration.box_mm = cv::Size2d(s.box_w_mm, s.box_h_mm);
  o.baseline.realisations = 200;
  const auto r = analyse(o);
  ASSERT_TRUE(r.main.baseline);
  double n_mean = 0;
  for (double n : r.main.particles) n_mean += n;
  n_mean /= double(r.main.particles.size());
  const double P = r.main.stats.species[1].fraction;
  const double analytic = std::sqrt((1 - P) / (P * n_mean));
  // bins differ a little in N, so the baseline is close to, not exactly, the equal-N formula
  EXPECT_NEAR(r.main.baseline->species[1].cov, analytic, 0.05 * analytic);
  // and a random mixture's measured CoV is near its baseline (pixel areas scatter a little more
  // than counts: particle sizes vary by 10 %)
  EXPECT_NEAR(r.main.stats.species[1].cov, r.main.baseline->species[1].cov, 0.35 * analytic);
}

TEST(ExactImages, MixingIndicesOfPrescribedBins) {
  const auto dir = testing_support::scratch("indices");
  cv::Mat3b img;
  const auto nb = prescribed_image(img, 1);
  cv::imwrite((dir / "indices.png").string(), img);
  AnalyseOptions o;
  o.image = dir / "indices.png";
  o.profile = write_profile(dir).string();
  o.calibration.mm_per_px = 1.0;
  const auto r = analyse(o);
  // B's overall fraction P, the bins' variance σ² (1/n), and N_k = 100 mm² / (π (1 mm)² / 4)
  double p = 0, mean = 0, ss = 0;
  for (int v : nb) p += v, mean += v / 100.0;
  p /= 6000, mean /= 60;
  for (int v : nb) ss += (v / 100.0 - mean) * (v / 100.0 - mean);
  const double var = ss / 60, s0 = p * (1 - p), sr = s0 * M_PI / 400;
  const auto json = nlohmann::json::parse(report::result_json(r));
  const auto& b = json["mixing_indices"]["species"][1];
  EXPECT_EQ(b["name"], "B");
  EXPECT_NEAR(b["variance"].get<double>(), var, 1e-12);
  EXPECT_NEAR(b["segregated_variance"].get<double>(), s0, 1e-12);
  EXPECT_NEAR(b["random_variance"].get<double>(), sr, 1e-12);
  EXPECT_NEAR(b["lacey"].get<double>(), (s0 - var) / (s0 - sr), 1e-12);
  EXPECT_NEAR(b["danckwerts"].get<double>(), var / s0, 1e-12);
  EXPECT_NEAR(b["cov_over_random"].get<double>(), r.main.stats.species[1].cov / r.main.baseline->species[1].cov, 1e-12);
  for (const char* k : {"lacey", "danckwerts", "cov_over_random"}) {
    EXPECT_TRUE(json["mixing_indices"]["definitions"][k].contains("formula")) << k;
    EXPECT_TRUE(json["mixing_indices"]["definitions"][k].contains("source")) << k;
  }
  // the grid offsets: (0, 0) is the anchored grid, and the block says how it was shifted
  const auto& g = json["grid_offsets"];
  EXPECT_EQ(g["steps"], 4);
  EXPECT_DOUBLE_EQ(g["step_mm"].get<double>(), 2.5);
  EXPECT_EQ(g["offsets"].size(), 16u);
  EXPECT_NEAR(g["species"][1]["anchored"].get<double>(), r.main.stats.species[1].cov, 1e-15);
  EXPECT_LE(g["species"][1]["min"].get<double>(), g["species"][1]["mean"].get<double>());
  EXPECT_GE(g["species"][1]["max"].get<double>(), g["species"][1]["mean"].get<double>());
}
