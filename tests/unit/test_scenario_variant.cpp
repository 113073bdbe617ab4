// self_contained_scenario: a shipped scenario with includes written as one file compiles to
// the same model from another folder; the rolling-friction and seed edits change only what
// they name; an edit that cannot apply is refused.
#include <fstream>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "scenario/scenario.hpp"
#include "scenario/variant.hpp"
#include "support/paths.hpp"

namespace {
const std::filesystem::path kRepose = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "assets/scenarios/repose-TAED-rolling.toml";

dem::Model load_copy(const std::string& text, const std::string& test) {
  const auto file = testing_support::scratch(test) / "elsewhere" / "scenario.toml";
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return scenario::load_scenario(file);
}

void expect_same_but_rolling(const dem::Model& a, const dem::Model& b) {
  ASSERT_EQ(a.materials.size(), b.materials.size());
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (std::size_t s = 0; s < a.shapes.size(); ++s) {
    EXPECT_EQ(a.shapes[s].name, b.shapes[s].name);
    EXPECT_DOUBLE_EQ(a.shapes[s].mass, b.shapes[s].mass);
  }
  ASSERT_EQ(a.pair_laws.size(), b.pair_laws.size());
  for (std::size_t k = 0; k < a.pair_laws.size(); ++k) {
    EXPECT_EQ(a.pair_laws[k].restitution, b.pair_laws[k].restitution);
    EXPECT_EQ(a.pair_laws[k].sliding_friction, b.pair_laws[k].sliding_friction);
    EXPECT_EQ(a.pair_laws[k].rolling_model, b.pair_laws[k].rolling_model);
  }
  EXPECT_EQ(a.time_step, b.time_step);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.factories.size(), b.factories.size());
  EXPECT_EQ(a.mesh_triangles.size(), b.mesh_triangles.size());
  EXPECT_EQ(a.rects.size(), b.rects.size());
}
}  // namespace

TEST(ScenarioVariant, SelfContainedCopyLoadsTheSameModelFromAnotherFolder) {
  const auto original = scenario::load_scenario(kRepose);
  const std::string text = scenario::self_contained_scenario(kRepose);
  EXPECT_EQ(text.find("\ninclude"), std::string::npos);
  const auto copy = load_copy(text, "variant-same");
  expect_same_but_rolling(original, copy);
  for (std::size_t k = 0; k < original.pair_laws.size(); ++k)
    EXPECT_EQ(original.pair_laws[k].rolling_friction, copy.pair_laws[k].rolling_friction);
  EXPECT_EQ(original.seed, copy.seed);
}

TEST(ScenarioVariant, RollingFrictionEditSetsEveryParticlePairAndNoOther) {
  const auto original = scenario::load_scenario(kRepose);
  scenario::ScenarioEdits edits;
  edits.rolling_friction = 0.0375;
  edits.seed = 7;
  const auto copy = load_copy(scenario::self_contained_scenario(kRepose, edits), "variant-rolling");
  expect_same_but_rolling(original, copy);
  EXPECT_EQ(copy.seed, 7u);
  const std::size_t n = copy.materials.size();
  int particle_pairs = 0;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      bool particle = false;
      for (const auto& s : copy.shapes) particle |= s.material == int(a) || s.material == int(b);
      if (particle) {
        EXPECT_EQ(copy.law(int(a), int(b)).rolling_friction, 0.0375) << a << "-" << b;
        ++particle_pairs;
      } else {
        EXPECT_EQ(copy.law(int(a), int(b)).rolling_friction, original.law(int(a), int(b)).rolling_friction);
      }
    }
  EXPECT_GT(particle_pairs, 0);
}

TEST(ScenarioVariant, RollingFrictionOnAPairWithoutARollingModelIsRefused) {
  const auto dir = testing_support::scratch("variant-none");
  std::string text;
  {
    std::ifstream in(std::filesystem::path(SEGHEAP_SOURCE_DIR) / "assets/scenarios/validation/pour.toml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = text.find("rolling_model = \"cdt\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 21, "rolling_model = \"none\"");
  std::ofstream(dir / "pour.toml") << text;
  scenario::ScenarioEdits edits;
  edits.rolling_friction = 0.05;
  try {
    scenario::self_contained_scenario(dir / "pour.toml", edits);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rolling_model \"none\""), std::string::npos) << e.what();
  }
}

TEST(ScenarioVariant, WidthScaleKeepsTheHeapWallToWall) {
  const auto paper = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "assets/scenarios/paper-clumped.toml";
  const auto original = scenario::load_scenario(paper);
  scenario::ScenarioEdits edits;
  edits.width_scale = 0.25;
  const auto scaled = load_copy(scenario::self_contained_scenario(paper, edits), "variant-scale");
  // box faces: the right wall moved in to a quarter of the width, the left one stayed
  double x_max = -1, x_min = 1;
  for (const auto& r : scaled.rects)
    if (std::abs(r.normal.x()) > 0.5) x_max = std::max(x_max, r.centre.x()), x_min = std::min(x_min, r.centre.x());
  EXPECT_NEAR(x_min, 0.0, 1e-12);
  EXPECT_NEAR(x_max, 0.191 / 4, 1e-12);
  ASSERT_EQ(scaled.factories.size(), 1u);
  EXPECT_NEAR(scaled.factories[0].region.base.x(), 0.191 / 8, 1e-12);  // over the new centre
  EXPECT_EQ(scaled.factories[0].counts[0], std::llround(57902 / 16.0));
  EXPECT_EQ(scaled.factories[0].counts[1], std::llround(52098 / 16.0));
  EXPECT_NEAR(scaled.domain_max.x(), original.domain_max.x() - 0.75 * 0.191, 1e-12);
  // the funnel follows the centre: its triangles' mean x
  double fx = 0;
  for (const auto& t : scaled.mesh_triangles) fx += (t.a.x() + t.b.x() + t.c.x()) / 3;
  EXPECT_NEAR(fx / double(scaled.mesh_triangles.size()), 0.191 / 8, 1e-4);
  // heights: the box a quarter as tall, the feed lowered so its height above the floor is a
  // quarter (outlet 215 -> 53.75 mm, the factory with it), the funnel's shape kept
  double side_z = 0, fz_min = 1, fz_max = -1;
  for (const auto& r : scaled.rects)
    if (std::abs(r.normal.x()) > 0.5) side_z = r.centre.z();
  for (const auto& t : scaled.mesh_triangles)
    for (const auto& v : {t.a, t.b, t.c}) fz_min = std::min(fz_min, v.z()), fz_max = std::max(fz_max, v.z());
  EXPECT_NEAR(side_z, 0.200 / 8, 1e-12);
  EXPECT_NEAR(fz_min, 0.215 / 4, 1e-9);
  EXPECT_NEAR(fz_max - fz_min, 0.050, 1e-9);
  EXPECT_NEAR(scaled.factories[0].region.base.z(), 0.250 - 0.75 * 0.215, 1e-12);
  EXPECT_EQ(scaled.shapes.size(), original.shapes.size());
  EXPECT_EQ(scaled.time_step, original.time_step);
}
