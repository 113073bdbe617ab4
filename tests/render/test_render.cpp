// The renderer on scenes whose pixels can be predicted, golden images, and the render ->
// analyse round trip. `render_tests --update-golden` rewrites tests/golden/.
#include <cmath>
#include <memory>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "analysis/calibration.hpp"
#include "analysis/labels.hpp"
#include "analysis/pipeline.hpp"
#include "core/error.hpp"
#include "render/render_file.hpp"
#include "render/renderer.hpp"
#include "support/paths.hpp"
#include "support/scenes.hpp"
#include "synth/render_truth.hpp"

namespace {

bool g_update_golden = false;

// One renderer for the whole run, destroyed before main returns: Mesa tears llvmpipe down
// in its own exit handlers, so a GL context must not outlive main (a static would).
std::unique_ptr<render::OsmesaRenderer> g_renderer;
struct RendererEnvironment : ::testing::Environment {
  void TearDown() override { g_renderer.reset(); }
};
render::OsmesaRenderer& gl() {
  if (!g_renderer) g_renderer = std::make_unique<render::OsmesaRenderer>();
  return *g_renderer;
}

render::SceneFrame frame(const snapshot::Snapshot& s, render::View v = render::View::Front, double px_per_mm = 10) {
  render::FrameOptions o;
  o.view = v;
  o.px_per_mm = px_per_mm;
  return render::frame_from_snapshot(s, o, "test");
}

std::int64_t count_colour(const cv::Mat3b& img, const render::Rgb& c) {
  std::int64_t n = 0;
  for (auto it = img.begin(); it != img.end(); ++it)
    if ((*it)[2] == c[0] && (*it)[1] == c[1] && (*it)[0] == c[2]) ++n;
  return n;
}

}  // namespace

TEST(Render, OneSphereIsADiscOfTheRightAreaInItsExactColour) {
  auto s = scenes::two_species(4.0e-3, 1e-3, {20, 10, 20});  // r = 40 px at 10 px/mm
  scenes::add(s, 0, 8.33e-3, 5e-3, 9.17e-3);
  const auto f = frame(s);
  const cv::Mat3b img = gl().draw(f, {});
  ASSERT_EQ(img.cols, 200);
  ASSERT_EQ(img.rows, 200);
  const auto n = count_colour(img, f.species[0].colour);
  EXPECT_NEAR(n / (M_PI * 40.0 * 40.0), 1.0, 0.005);
  // and exactly the pixels whose centres lie inside the silhouette (float rounding aside)
  std::int64_t inside = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) inside += std::hypot(x + 0.5 - 83.3, (200 - y - 0.5) - 91.7) <= 40.0;
  EXPECT_NEAR(double(n), double(inside), 4.0);
  // every pixel is the species colour or the background: nothing blended
  EXPECT_EQ(n + count_colour(img, f.background), std::int64_t(img.total()));
  // centred where it should be: x = 83 px from the left, z = 91 px up from the bottom
  EXPECT_EQ(img(200 - 92, 83), cv::Vec3b(200, 90, 40));
  EXPECT_EQ(img(200 - 92, 83 + 41), cv::Vec3b(28, 25, 25));
  EXPECT_EQ(img(200 - 92, 83 - 39), cv::Vec3b(200, 90, 40));
}

TEST(Render, NearerSphereWinsAndIntersectionCurveIsWhereRayCastingPutsIt) {
  // A at x = 8 mm, depth 5 mm; B at x = 10 mm, 1 mm deeper; both r = 2 mm, same height.
  auto s = scenes::two_species(2e-3, 2e-3, {20, 12, 20});
  scenes::add(s, 0, 8e-3, 5e-3, 10e-3);
  scenes::add(s, 1, 10e-3, 6e-3, 10e-3);
  const auto f = frame(s, render::View::Front, 20);
  const cv::Mat3b img = gl().draw(f, {});
  // along the centre row the surfaces meet where 5 - sqrt(4 - (x-8)^2) = 6 - sqrt(4 - (x-10)^2)
  auto gap = [](double x) { return (5 - std::sqrt(4 - (x - 8) * (x - 8))) - (6 - std::sqrt(4 - (x - 10) * (x - 10))); };
  double lo = 8.5, hi = 9.99;
  for (int i = 0; i < 60; ++i) (gap(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  const double x_cross_px = 0.5 * (lo + hi) * 20;
  const int row = img.rows - 200;  // z = 10 mm, pixel row whose centre is 0.5 px above
  int first_b = -1;
  for (int x = 0; x < img.cols; ++x)
    if (img(row, x) == cv::Vec3b(190, 220, 230)) {
      first_b = x;
      break;
    }
  EXPECT_NEAR(first_b + 0.5, x_cross_px, 1.0);
  // left of the crossing A is nearer; at B's centre B is the only one left
  EXPECT_EQ(img(row, int(x_cross_px) - 3), cv::Vec3b(200, 90, 40));
  EXPECT_EQ(img(row, 200 + 30), cv::Vec3b(190, 220, 230));
}

TEST(Render, MidViewShowsTheCutCrossSectionAndHidesWhatIsInFront) {
  auto s = scenes::two_species(2e-3, 1.5e-3, {20, 16, 20});
  scenes::add(s, 0, 6e-3, 7e-3, 10e-3);   // straddles the cut at y = 8 mm: section radius sqrt(4 - 1)
  scenes::add(s, 1, 14e-3, 4e-3, 10e-3);  // wholly in front of the cut: gone
  const auto f = frame(s, render::View::Mid);
  const cv::Mat3b img = gl().draw(f, {});
  EXPECT_EQ(count_colour(img, f.species[1].colour), 0);
  EXPECT_NEAR(count_colour(img, f.species[0].colour) / (M_PI * 3.0 * 100.0), 1.0, 0.01);
}

TEST(Render, BackViewIsMirrored) {
  auto s = scenes::two_species(1e-3, 1e-3, {20, 10, 10});
  scenes::add(s, 0, 3e-3, 5e-3, 5e-3);
  const auto f = frame(s, render::View::Back);
  const cv::Mat3b img = gl().draw(f, {});
  EXPECT_EQ(img(50, 170), cv::Vec3b(200, 90, 40));  // x = 3 mm seen from behind: 17 mm from the left
  EXPECT_EQ(img(50, 30), cv::Vec3b(28, 25, 25));
}

TEST(Render, CullingDropsMostOfADeepPileAndChangesNoPixel) {
  const auto s = scenes::random_pile(40000, 7, 40, 16, 30);  // ~5 spheres deep at the wall
  for (auto v : {render::View::Front, render::View::Mid}) {
    const auto f = frame(s, v);
    render::DrawStats with, without;
    const cv::Mat3b a = gl().draw(f, {render::Style::Analysis, true}, &with);
    const cv::Mat3b b = gl().draw(f, {render::Style::Analysis, false}, &without);
    EXPECT_LT(with.cull.kept, with.cull.before / 2) << render::to_string(v);
    cv::Mat diff;
    cv::compare(a.reshape(1), b.reshape(1), diff, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(diff), 0) << render::to_string(v);  // the bound stated in screen.hpp
  }
}

// The cull's skipping (tiles, nearest-first order, bands per thread) is an optimisation only:
// it must keep exactly the spheres a plain depth buffer of every pixel centre says are
// nearest somewhere, within eps, in their original order.
TEST(Render, CullingKeepsExactlyTheSpheresAPlainDepthBufferKeeps) {
  const auto s = scenes::random_pile(40000, 11, 40, 16, 30);
  for (auto v : {render::View::Front, render::View::Mid, render::View::Back}) {
    render::ScreenScene scene = render::project(frame(s, v, 7.3));
    const auto all = scene.spheres;
    const int w = scene.width, h = scene.height;
    const float eps = 1e-5f * (scene.far - scene.near);
    auto visit = [&](const render::ScreenSphere& q, auto&& f) {
      for (int j = 0; j < h; ++j)
        for (int i = std::max(0, int(q.x - q.r) - 1); i < std::min(w, int(q.x + q.r) + 2); ++i) {
          const float dx = i + 0.5f - q.x, dy = j + 0.5f - q.y, d2 = dx * dx + dy * dy;
          if (d2 > q.r * q.r) continue;
          const float hh = std::sqrt(q.r * q.r - d2);
          if (q.depth + hh <= scene.clip) continue;
          f(std::size_t(j) * w + i, std::max(scene.clip, q.depth - hh));
        }
    };
    std::vector<float> z(std::size_t(w) * h, INFINITY);
    for (const auto& q : all) visit(q, [&](std::size_t px, float d) { z[px] = std::min(z[px], d); });
    std::vector<render::ScreenSphere> expected;
    for (const auto& q : all) {
      bool keep = false;
      visit(q, [&](std::size_t px, float d) { keep = keep || d <= z[px] + eps; });
      if (keep) expected.push_back(q);
    }
    // on one thread (as while the GL context is made) and on OpenMP's: the same spheres
    for (const int threads : {1, 0}) {
      render::ScreenScene culled = scene;
      const auto st = render::cull_hidden(culled, threads);
      EXPECT_EQ(st.before, all.size());
      ASSERT_EQ(culled.spheres.size(), expected.size()) << render::to_string(v) << ", threads " << threads;
      ASSERT_LT(expected.size(), all.size() / 2);
      for (std::size_t k = 0; k < expected.size(); ++k)
        ASSERT_TRUE(culled.spheres[k].x == expected[k].x && culled.spheres[k].y == expected[k].y &&
                    culled.spheres[k].depth == expected[k].depth && culled.spheres[k].r == expected[k].r)
            << render::to_string(v) << " sphere " << k << ", threads " << threads;
    }
  }
}

TEST(Render, NullRendererGivesTheFrameSizeWithoutGl) {
  auto s = scenes::two_species(1e-3, 1e-3, {19.1, 16, 20});
  scenes::add(s, 0, 3e-3, 5e-3, 5e-3);
  render::NullRenderer r;
  const cv::Mat3b img = r.draw(frame(s), {});
  EXPECT_EQ(img.cols, 191);
  EXPECT_EQ(img.rows, 200);
  EXPECT_EQ(r.frames, 1);
}

TEST(Render, BadRequestsAreRefusedWithTheOption) {
  auto s = scenes::two_species(1e-3, 1e-3, {20, 10, 10});
  scenes::add(s, 0, 3e-3, 5e-3, 5e-3);
  render::FrameOptions o;
  o.px_per_mm = 1000;  // 20000 px wide
  EXPECT_THROW(render::frame_from_snapshot(s, o, "t"), core::InputError);
  EXPECT_THROW(render::parse_view("side"), core::InputError);
  EXPECT_THROW(render::encode_image(cv::Mat3b(1, 1), "x.bmp"), core::InputError);
  s.materials[0].colour = {27, 26, 30};  // next to the background
  EXPECT_THROW(render::frame_from_snapshot(s, {}, "t"), core::InputError);
}

// Golden images: a fixed pile in both styles. The analysis style must match exactly; the
// photo style (shading computed in floating point by llvmpipe) within a small tolerance.
TEST(Render, GoldenImages) {
  const auto s = scenes::random_pile(3000, 11, 30, 10, 20);
  const auto dir = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "tests/golden";
  for (auto style : {render::Style::Analysis, render::Style::Photo}) {
    const std::string name = style == render::Style::Analysis ? "pile-front-analysis.png" : "pile-front-photo.png";
    const cv::Mat3b img = gl().draw(frame(s, render::View::Front, 8), {style, true});
    if (g_update_golden) {
      cv::imwrite((dir / name).string(), img);
      continue;
    }
    const cv::Mat3b golden = cv::imread((dir / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(golden.empty()) << name << " missing: run render_tests --update-golden";
    ASSERT_EQ(golden.size(), img.size());
    cv::Mat diff;
    cv::absdiff(img, golden, diff);
    double worst;
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    if (style == render::Style::Analysis) EXPECT_EQ(worst, 0) << name;
    else EXPECT_LE(worst, 3) << name;
  }
}

// Render -> file + sidecar -> `analyse` with nothing typed: the per-bin fractions equal the
// species pixels counted straight from the pixel buffer.
TEST(Render, RoundTripThroughAnalyseGivesThePixelCounts) {
  const auto s = scenes::random_pile(30000, 3, 60, 16, 40);
  const auto dir = testing_support::scratch("render-roundtrip");
  render::RenderRequest req;
  req.source = "pile";
  const auto r = render::render_to_file(s, req, dir / "front.png", gl());
  ASSERT_TRUE(std::filesystem::exists(dir / "front.json"));

  analysis::AnalyseOptions opt;
  opt.image = dir / "front.png";
  opt.bin_mm = 5;
  opt.baseline.realisations = 10;
  const auto res = analysis::analyse(opt);
  EXPECT_EQ(res.calibration.method, "sidecar");
  EXPECT_EQ(res.label_counts.unclassified_px, 0);
  ASSERT_EQ(res.profile.species.size(), 2u);
  EXPECT_EQ(res.profile.species[0].name, "A");
  ASSERT_GT(res.main.stats.used.size(), 10u);

  const cv::Mat1b labels = synth::labels_of_render(r.pixels, r.frame);
  const auto& grid = res.main.grid;
  for (std::size_t u = 0; u < res.main.stats.used.size(); ++u) {
    const auto& b = res.main.counts[res.main.stats.used[u]];
    std::int64_t n[2] = {0, 0};
    for (int y = 0; y < labels.rows; ++y)
      for (int x = 0; x < labels.cols; ++x)
        if (grid.col_of(x) == b.col && grid.row_of(y) == b.row && labels(y, x) < 2) ++n[labels(y, x)];
    ASSERT_GT(n[0] + n[1], 0);
    EXPECT_DOUBLE_EQ(res.main.stats.fraction[0][u], double(n[0]) / double(n[0] + n[1])) << "bin " << b.col << "," << b.row;
  }
}

TEST(Render, PhotoStyleTruthMatchesTheAnalysisRender) {
  const auto s = scenes::random_pile(30000, 5, 60, 16, 40);
  render::RenderRequest req;
  req.draw.style = render::Style::Photo;
  req.photo.perspective = 0.03;
  auto photo = render::render_image(s, req, gl());
  const auto truth = nlohmann::json::parse(synth::render_truth_json(req, photo, gl(), 5, 0.9));
  EXPECT_EQ(truth["corners_px"].size(), 4u);
  EXPECT_GT(truth["bins"].size(), 10u);
  const double fa = truth["species"][0]["fraction"], fb = truth["species"][1]["fraction"];
  EXPECT_NEAR(fa + fb, 1.0, 1e-12);
  // the photo is not flat: shading and noise make many distinct colours
  cv::Mat1b grey;
  cv::extractChannel(photo.pixels, grey, 1);
  double lo, hi;
  cv::minMaxLoc(grey, &lo, &hi);
  EXPECT_GT(hi - lo, 100);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new RendererEnvironment);
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--update-golden") g_update_golden = true;
  return RUN_ALL_TESTS();
}
