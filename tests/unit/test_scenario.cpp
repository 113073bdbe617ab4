// Scenario loading: every bad value is an error naming file, line and key; nothing runs.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "scenario/scenario.hpp"
#include "support/paths.hpp"
#include <cmath>
#include <fstream>
#include "support/dem_cases.hpp"

using namespace dem_cases;

namespace {

std::string good(const std::string& extra_particle = "") {
  return simulation(1e-6, 0, 0, -9.81, 0.1) + material("A", 1000, 25e6, 0.25) + material("W", 1190, 250e6, 0.25) +
         interaction("A", "A", 0.3, 0.5, 0.01, "cdt") + interaction("A", "W", 0.3, 0.4) + sphere_shape("ball", "A", 5e-4) +
         plane(0, 0, 1, "W") + particle("ball", 0, 0, 0.01) + extra_particle;
}

std::string error_of(const std::string& text) {
  try {
    compile(text);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

void replace(std::string& s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  ASSERT_NE(p, std::string::npos) << from;
  s.replace(p, from.size(), to);
}

}  // namespace

TEST(Scenario, GoodScenarioCompiles) {
  const auto m = compile(good());
  EXPECT_EQ(m.materials.size(), 2u);
  EXPECT_EQ(m.bodies.size(), 1u);
  EXPECT_NEAR(m.shapes[0].mass, 1000 * 4.0 / 3.0 * M_PI * 1.25e-10, 1e-15);
  EXPECT_EQ(m.law(0, 0).rolling_model, dem::RollingModel::Cdt);
  EXPECT_NEAR(m.law(0, 1).sliding_friction, 0.4, 0);
  EXPECT_EQ(m.law(1, 0).sliding_friction, m.law(0, 1).sliding_friction);
}

TEST(Scenario, UnknownKeyNamesFileLineAndKey) {
  std::string t = good();
  replace(t, "duration = 1.0", "duration = 1.0\ndurration = 2.0");
  EXPECT_EQ(error_of(t), "test.toml:3: simulation.durration: unknown key");
  t = good() + "[[particle]]\nshape = \"ball\"\nposition = [0.0, 0.0, 0.02]\nspin = 3.0\n";
  EXPECT_NE(error_of(t).find("particle[1].spin: unknown key"), std::string::npos) << error_of(t);
}

TEST(Scenario, WrongTypeIsNamed) {
  std::string t = good();
  replace(t, "density = 1000.0", "density = \"heavy\"");
  EXPECT_NE(error_of(t).find("material[0].density: expected a number"), std::string::npos) << error_of(t);
}

TEST(Scenario, BadPhysicalValuesAreRefused) {
  std::string t = good();
  replace(t, "0.0, 0.0, 0.0, 0.00050000000000000001", "0.0, 0.0, 0.0, -0.0005");
  EXPECT_NE(error_of(t).find("radius <= 0"), std::string::npos) << error_of(t);
  for (const char* e : {"0.0", "1.2", "-0.3"}) {
    t = good();
    replace(t, "restitution = 0.29999999999999999", std::string("restitution = ") + e);
    EXPECT_NE(error_of(t).find("interaction[0].restitution: must be in (0, 1]"), std::string::npos) << error_of(t);
  }
  t = good();
  replace(t, "sliding_friction = 0.5", "sliding_friction = -0.5");
  EXPECT_NE(error_of(t).find("interaction[0].sliding_friction: must be >= 0"), std::string::npos) << error_of(t);
  t = good();
  replace(t, "rolling_model = \"cdt\"", "rolling_model = \"typeA\"");
  EXPECT_NE(error_of(t).find("rolling_model"), std::string::npos) << error_of(t);
}

TEST(Scenario, MissingMaterialPairIsAnError) {
  std::string t = good();
  replace(t, interaction("A", "W", 0.3, 0.4), "");
  EXPECT_NE(error_of(t).find("missing [[interaction]] for materials [\"A\", \"W\"]"), std::string::npos) << error_of(t);
}

TEST(Scenario, ParticleOutsideTheDomainIsAnError) {
  const std::string e = error_of(good(particle("ball", 0, 0, 0.5)));
  EXPECT_NE(e.find("particle[1].position: outside simulation.domain"), std::string::npos) << e;
  EXPECT_NE(e.find("test.toml:"), std::string::npos) << e;
}

TEST(Scenario, UnknownNamesAndUnsupportedFeatures) {
  EXPECT_NE(error_of(good(particle("cube", 0, 0, 0.02))).find("unknown shape 'cube'"), std::string::npos);
  std::string t = good();
  replace(t, "type = \"plane\"", "type = \"cone\"");
  EXPECT_NE(error_of(t).find("wall[0].type: expected \"plane\", \"box\", \"mesh\" or \"funnel\""), std::string::npos) << error_of(t);
  EXPECT_NE(error_of(good() + "[[factory]]\nrate = 1\n").find("factory[0].region: missing"), std::string::npos)
      << error_of(good() + "[[factory]]\nrate = 1\n");
  EXPECT_NE(error_of("[simulation\n").find("test.toml:1"), std::string::npos);
}

TEST(Scenario, TimeStepAutoAndWarning) {
  std::string t = good();
  replace(t, "time_step = 9.9999999999999995e-07", "time_step = \"auto\"\nrayleigh_fraction = 0.25");
  const auto m = compile(t);
  EXPECT_TRUE(m.time_step_auto);
  EXPECT_NEAR(m.time_step, 0.25 * dem::rayleigh_time(5e-4, m.materials[0]), 1e-18);
  t = good();
  replace(t, "time_step = 9.9999999999999995e-07", "time_step = 8.0e-6");  // > 30 % of ~1e-5 s
  const auto w = compile(t);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("Rayleigh"), std::string::npos);
}

TEST(Scenario, BoxWallFacesAndOpenSides) {
  std::string t = good();
  replace(t, plane(0, 0, 1, "W"),
          "[[wall]]\ntype = \"box\"\nmin = [-0.05, -0.05, 0.0]\nmax = [0.05, 0.05, 0.05]\nopen = [\"z+\"]\nmaterial = \"W\"\n");
  const auto m = compile(t);
  EXPECT_EQ(m.rects.size(), 5u);
  for (const auto& r : m.rects) EXPECT_NEAR(r.normal.dot(dem::Vec3(0, 0, 0.025) - r.centre) > 0, 1, 0);
}

// The shipped paper scenarios compile, with their included materials, interactions and walls.
TEST(Scenario, PaperScenariosCompileFromTheirIncludes) {
  const auto dir = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "assets/scenarios";
  for (const char* name : {"paper-clumped.toml", "paper-rolling.toml", "demo.toml", "repose-TAED.toml", "repose-BP.toml"}) {
    const auto m = scenario::load_scenario(dir / name);
    EXPECT_GE(m.materials.size(), 3u) << name;
    EXPECT_TRUE(m.has_container) << name;
    EXPECT_FALSE(m.meshes.empty()) << name;  // the funnel
  }
  const auto c = scenario::load_scenario(dir / "paper-clumped.toml");
  ASSERT_EQ(c.factories.size(), 1u);
  EXPECT_EQ(c.factories[0].total(), 57902 + 52098);
  // BP-TAED as the materials file documents: restitution 0.30, friction 0.69, rolling 0.01
  int bp = -1, taed = -1;
  for (std::size_t i = 0; i < c.materials.size(); ++i) {
    if (c.materials[i].name == "BP") bp = int(i);
    if (c.materials[i].name == "TAED") taed = int(i);
  }
  const auto& law = c.law(bp, taed);
  EXPECT_DOUBLE_EQ(law.restitution, 0.30);
  EXPECT_DOUBLE_EQ(law.sliding_friction, 0.69);
  EXPECT_DOUBLE_EQ(law.rolling_friction, 0.01);
  const auto r = scenario::load_scenario(dir / "paper-rolling.toml");
  EXPECT_DOUBLE_EQ(r.law(bp, taed).rolling_friction, 0.073);
  // clumps from their files: the union's volume-equivalent diameter is Table 2's
  for (const auto& sh : c.shapes) {
    const double d = std::cbrt(6 * sh.volume / M_PI);
    EXPECT_NEAR(d, sh.name == "TAED-5" ? 938e-6 : 1058e-6, 3e-6) << sh.name;
  }
}

// A fast variant of a paper heap is the paper-faithful one with two documented changes only:
// the particles' shear modulus halved (walls as they were) and the time step at 0.3 of the
// Rayleigh time, so its step is 1.5 x sqrt(2) times the faithful one's.
namespace {
void expect_fast_variant_of(const dem::Model& paper, const dem::Model& fast) {
  EXPECT_NEAR(fast.time_step / paper.time_step, 1.5 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(fast.skin, paper.skin);
  EXPECT_EQ(fast.skin_min, paper.skin_min);
  EXPECT_EQ(fast.skin_steps, paper.skin_steps);
  ASSERT_EQ(fast.materials.size(), paper.materials.size());
  for (std::size_t i = 0; i < paper.materials.size(); ++i) {
    const auto &p = paper.materials[i], &f = fast.materials[i];
    EXPECT_EQ(f.name, p.name);
    EXPECT_DOUBLE_EQ(f.density, p.density) << p.name;
    EXPECT_DOUBLE_EQ(f.poisson_ratio, p.poisson_ratio) << p.name;
    EXPECT_DOUBLE_EQ(f.shear_modulus, p.name == "Perspex" ? p.shear_modulus : p.shear_modulus / 2) << p.name;
    for (std::size_t j = 0; j < paper.materials.size(); ++j) {
      EXPECT_DOUBLE_EQ(fast.law(int(i), int(j)).restitution, paper.law(int(i), int(j)).restitution);
      EXPECT_DOUBLE_EQ(fast.law(int(i), int(j)).sliding_friction, paper.law(int(i), int(j)).sliding_friction);
      EXPECT_DOUBLE_EQ(fast.law(int(i), int(j)).rolling_friction, paper.law(int(i), int(j)).rolling_friction);
    }
  }
  ASSERT_EQ(fast.shapes.size(), paper.shapes.size());
  for (std::size_t i = 0; i < paper.shapes.size(); ++i) {
    EXPECT_EQ(fast.shapes[i].name, paper.shapes[i].name);
    EXPECT_EQ(fast.shapes[i].radii, paper.shapes[i].radii) << paper.shapes[i].name;
    EXPECT_DOUBLE_EQ(fast.shapes[i].mass, paper.shapes[i].mass) << paper.shapes[i].name;
  }
  ASSERT_EQ(fast.factories.size(), 1u);
  ASSERT_EQ(paper.factories.size(), 1u);
  EXPECT_EQ(fast.factories[0].total(), paper.factories[0].total());
  EXPECT_DOUBLE_EQ(fast.factories[0].rate, paper.factories[0].rate);
  EXPECT_EQ(fast.meshes.size(), paper.meshes.size());
  EXPECT_EQ(fast.rects.size(), paper.rects.size());
  EXPECT_TRUE(fast.settled.enabled);
  EXPECT_DOUBLE_EQ(fast.settled.kinetic_energy_per_body, paper.settled.kinetic_energy_per_body);
  EXPECT_DOUBLE_EQ(fast.settled.hold, paper.settled.hold);
  EXPECT_DOUBLE_EQ(fast.settled.max_speed, paper.settled.max_speed);
}
}  // namespace

TEST(Scenario, FastRollingHeapChangesOnlyTheParticlesModulusAndTheTimeStep) {
  const auto dir = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "assets/scenarios";
  const auto paper = scenario::load_scenario(dir / "paper-rolling.toml");
  // both keep per-sphere skins, a slow sphere's a quarter of a falling one's
  EXPECT_TRUE(paper.per_sphere_skin());
  EXPECT_NEAR(paper.skin_min / paper.skin, 0.25, 1e-3);
  expect_fast_variant_of(paper, scenario::load_scenario(dir / "paper-rolling-fast.toml"));
}

TEST(Scenario, FastClumpedHeapChangesOnlyTheParticlesModulusAndTheTimeStep) {
  const auto dir = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "assets/scenarios";
  const auto paper = scenario::load_scenario(dir / "paper-clumped.toml");
  // both keep per-sphere skins: half the largest radius for a moving sphere, a quarter of that
  // for a slow one
  EXPECT_TRUE(paper.per_sphere_skin());
  EXPECT_NEAR(paper.skin, 0.5 * 4.583047986e-4, 1e-6);
  EXPECT_NEAR(paper.skin_min / paper.skin, 0.25, 1e-3);
  expect_fast_variant_of(paper, scenario::load_scenario(dir / "paper-clumped-fast.toml"));
}

// The mean energy alone falls below its threshold while a stream's last bodies are still in
// the air and the flanks still flow: the paper's heaps wait for every body to be slow.
TEST(Scenario, PaperHeapsStopOnlyWhenEveryBodyIsSlow) {
  const auto dir = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "assets/scenarios";
  for (const char* name : {"paper-rolling.toml", "paper-clumped.toml", "paper-rolling-fast.toml", "paper-clumped-fast.toml"}) {
    const auto m = scenario::load_scenario(dir / name);
    EXPECT_TRUE(m.settled.enabled) << name;
    EXPECT_DOUBLE_EQ(m.settled.max_speed, 0.1) << name;
  }
}

TEST(Scenario, ErrorsInAnIncludedFileNameThatFile) {
  const auto dir = testing_support::scratch("include");
  std::ofstream(dir / "mats.toml") << "[[material]]\nname = \"A\"\ndensity = -1.0\nshear_modulus = 1e6\npoisson_ratio = 0.25\n";
  std::ofstream(dir / "run.toml") << "include = [\"mats.toml\"]\n" + dem_cases::simulation(1e-6);
  try {
    scenario::load_scenario(dir / "run.toml");
    FAIL() << "accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mats.toml:3: material[0].density"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "run2.toml") << "include = [\"nope.toml\"]\n[simulation]\nduration = 0.1\n";
  EXPECT_THROW(scenario::load_scenario(dir / "run2.toml"), core::InputError);
}

// the first line of `text` that starts with `key = ` becomes `line`
std::string with_line(std::string text, const std::string& key, const std::string& line) {
  const auto at = text.find("\n" + key + " = ");
  EXPECT_NE(at, std::string::npos) << key << "\n" << text;
  if (at == std::string::npos) return text;
  text.replace(at + 1, text.find('\n', at + 1) - at - 1, line);
  return text;
}

TEST(Scenario, NonFiniteNumbersAreRefusedAtLoadNamingTheKey) {
  struct Case {
    std::string key, line, where;
  };
  const std::vector<Case> cases = {
      {"duration", "duration = inf", "simulation.duration"},
      {"duration", "duration = nan", "simulation.duration"},
      {"time_step", "time_step = inf", "simulation.time_step"},
      {"gravity", "gravity = [0, nan, -9.81]", "simulation.gravity"},
      {"density", "density = inf", "material[0].density"},
      {"shear_modulus", "shear_modulus = nan", "material[0].shear_modulus"},
      {"spheres", "spheres = [[0, 0, 0, inf]]", "shape[0].spheres"},
      {"spheres", "spheres = [[nan, 0, 0, 0.0005]]", "shape[0].spheres"},
      {"position", "position = [inf, 0, 0.01]", "particle[0].position"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(with_line(good(), c.key, c.line));
    EXPECT_NE(e.find(c.where), std::string::npos) << c.line << " -> " << e;
  }
}

TEST(Scenario, RunsThatCouldNeverEndOrSnapshotEveryStepAreRefused) {
  std::string e = error_of(with_line(good(), "time_step", "time_step = 1e-300"));
  EXPECT_NE(e.find("simulation.time_step: simulation.duration 1 s at a time step of 1e-300 s"), std::string::npos) << e;
  e = error_of(with_line(good(), "duration", "duration = 1e300"));
  EXPECT_NE(e.find("simulation.duration: simulation.duration 1e+300 s"), std::string::npos) << e;
  EXPECT_NE(e.find("more than 1e+12"), std::string::npos) << e;
  e = error_of(good() + "[output]\nsnapshot_every = 1e-9\n");
  EXPECT_NE(e.find("output.snapshot_every: is shorter than the time step"), std::string::npos) << e;
  // inf stays the rigid wall's modulus, but a particle's material must be finite
  e = error_of(with_line(good(), "shear_modulus", "shear_modulus = inf"));
  EXPECT_NE(e.find("shear_modulus = inf is for rigid walls"), std::string::npos) << e;
}

TEST(Scenario, FactoryCountsBeyondMaxSpheresAreRefusedBeforeAnythingIsAllocated) {
  const std::string factory =
      "[[factory]]\nregion = { type = \"box\", min = [-0.01, -0.01, 0.02], max = [0.01, 0.01, 0.04] }\n"
      "mix = [{ shape = \"ball\", count = 1000000000000 }]\nrate = 1000.0\n";
  std::string e = error_of(good() + factory);
  EXPECT_NE(e.find("factory[0].mix: the particles and factories so far add up to 1e+12 spheres, more than simulation.max_spheres = 1e+08"),
            std::string::npos) << e;
  // the limit is the scenario's to raise or lower
  std::string thousand = factory;
  replace(thousand, "count = 1000000000000", "count = 1000");
  e = error_of(with_line(good(), "duration", "duration = 1.0\nmax_spheres = 500") + thousand);
  EXPECT_NE(e.find("more than simulation.max_spheres = 500"), std::string::npos) << e;
  EXPECT_EQ(error_of(with_line(good(), "duration", "duration = 1.0\nmax_spheres = 2000") + thousand), "(no error)");
}

TEST(Scenario, AClumpWhoseSpheresDoNotOverlapIsRefused) {
  // two 0.5 mm spheres 2 mm apart: two bodies, not a clump (its mass properties would be nonsense)
  const std::string apart = "[[shape]]\nname = \"pair\"\nmaterial = \"A\"\nspheres = [[0.0, 0.0, 0.0, 5e-4], [2e-3, 0.0, 0.0, 5e-4]]\n";
  std::string e = error_of(good() + apart);
  EXPECT_NE(e.find("shape[1].spheres: shape 'pair': its spheres form 2 separate bodies (sphere 2 overlaps nothing joined to sphere 1)"),
            std::string::npos) << e;
  // a chain joined only through its middle sphere is one body; touching without overlap is not
  const std::string chain =
      "[[shape]]\nname = \"chain\"\nmaterial = \"A\"\nspheres = [[0.0, 0.0, 0.0, 5e-4], [1.6e-3, 0.0, 0.0, 5e-4], [8e-4, 0.0, 0.0, 5e-4]]\n";
  EXPECT_EQ(error_of(good() + chain), "(no error)");
  const std::string touching = "[[shape]]\nname = \"kiss\"\nmaterial = \"A\"\nspheres = [[0.0, 0.0, 0.0, 5e-4], [1e-3, 0.0, 0.0, 5e-4]]\n";
  EXPECT_NE(error_of(good() + touching).find("2 separate bodies"), std::string::npos);
}

TEST(Scenario, WholeNumbersOutOfRangeAreRefusedNotCast) {
  // (casting 1e58 to an int is undefined behaviour: found by fuzz/fuzz_scenario's kind of input)
  for (const char* v : {"1e58", "-1", "2.5"}) {
    std::string t = good();
    replace(t, "[simulation]\n", std::string("[simulation]\nthreads = ") + v + "\n");
    EXPECT_NE(error_of(t).find("simulation.threads: must be a whole number from 0 to 4096"), std::string::npos) << error_of(t);
    t = good();
    replace(t, "[simulation]\n", std::string("[simulation]\nseed = ") + v + "\n");
    EXPECT_NE(error_of(t).find("simulation.seed: must be a whole number from 0 to 9e15"), std::string::npos) << error_of(t);
  }
}

// Per-sphere skins: skin is then the widest, skin_min the narrowest and skin_steps how many
// steps of its speed a sphere's skin covers; without skin_min every sphere has the one skin.
TEST(Scenario, PerSphereSkinsAreBoundedAndNeedTheirNarrowest) {
  const auto one = compile(good());
  EXPECT_FALSE(one.per_sphere_skin());
  EXPECT_EQ(one.skin_min, one.skin);
  std::string t = good();
  replace(t, "duration = 1.0", "duration = 1.0\nskin = 5e-4\nskin_min = 1e-4\nskin_steps = 40");
  const auto m = compile(t);
  EXPECT_TRUE(m.per_sphere_skin());
  EXPECT_EQ(m.skin, 5e-4);
  EXPECT_EQ(m.skin_min, 1e-4);
  EXPECT_EQ(m.skin_steps, 40);
  t = good();
  replace(t, "duration = 1.0", "duration = 1.0\nskin_min = 1e-4");
  EXPECT_EQ(compile(t).skin_steps, 50);  // the default
  EXPECT_EQ(compile(t).skin, 2.5e-4);    // the widest: half the largest radius, as one skin
  replace(t, "skin_min = 1e-4", "skin_min = 3e-4");
  EXPECT_EQ(error_of(t), "test.toml:3: simulation.skin_min: is 0.0003 m, above the largest skin (skin = 0.00025 m, half the largest radius)");
  for (const char* bad : {"skin_min = 0.0", "skin_min = -1e-4"}) {
    t = good();
    replace(t, "duration = 1.0", std::string("duration = 1.0\n") + bad);
    EXPECT_EQ(error_of(t), "test.toml:3: simulation.skin_min: must be > 0") << bad;
  }
  for (const char* bad : {"skin_steps = 0", "skin_steps = 2.5", "skin_steps = 1e7"}) {
    t = good();
    replace(t, "duration = 1.0", std::string("duration = 1.0\nskin_min = 1e-4\n") + bad);
    EXPECT_EQ(error_of(t), "test.toml:4: simulation.skin_steps: must be a whole number of steps from 1 to 1000000") << bad;
  }
  t = good();
  replace(t, "duration = 1.0", "duration = 1.0\nskin_steps = 40");
  EXPECT_EQ(error_of(t), "test.toml:3: simulation.skin_steps: sets per-sphere skins, which need skin_min");
}
