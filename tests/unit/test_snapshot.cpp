#include <cmath>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dem/simulation.hpp"
#include "scenario/scenario.hpp"
#include "snapshot/checkpoint.hpp"
#include "snapshot/from_state.hpp"
#include "snapshot/snapshot.hpp"
#include "snapshot/vtk.hpp"
#include "support/dem_cases.hpp"
#include "support/paths.hpp"

using namespace dem_cases;

namespace {
snapshot::Snapshot sample() {
  const auto m = compile(simulation(1e-6) + material("A", 1000, 25e6, 0.25) + interaction("A", "A", 0.3, 0.5) +
                         "[[shape]]\nname = \"pair\"\nmaterial = \"A\"\nspheres = [[0.0, 0.0, 0.0, 4e-4], [5e-4, 0.0, 0.0, 3e-4]]\n" +
                         particle("pair", 0.01, 0.02, 0.03, 1, 2, 3, 4, 5, 6));
  return snapshot::from_state(m, dem::initial_state(m));
}
std::string refusal(const std::string& bytes) {
  try {
    snapshot::decode(bytes, "x.snap");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(accepted)";
}
}  // namespace

TEST(Snapshot, RoundTripsExactly) {
  const auto s = sample();
  const auto back = snapshot::decode(snapshot::encode(s), "mem");
  ASSERT_EQ(back.bodies.size(), 1u);
  EXPECT_EQ(back.bodies[0].position, s.bodies[0].position);
  EXPECT_EQ(back.bodies[0].angular_velocity, s.bodies[0].angular_velocity);
  EXPECT_EQ(back.shapes[0].spheres, s.shapes[0].spheres);
  EXPECT_EQ(back.materials[0].name, "A");
}

TEST(Snapshot, RefusesForeignTruncatedAndCorruptData) {
  const std::string good = snapshot::encode(sample());
  EXPECT_NE(refusal("hello world, not a snapshot").find("not a segheap snapshot"), std::string::npos);
  EXPECT_NE(refusal(good.substr(0, good.size() - 20)).find("checksum"), std::string::npos);
  EXPECT_NE(refusal(good.substr(0, 12)).find("truncated"), std::string::npos);
  std::string flipped = good;
  flipped[40] ^= 0x10;
  EXPECT_NE(refusal(flipped).find("checksum"), std::string::npos);
  std::string version = good;
  version[8] = 9;
  EXPECT_NE(refusal(version).find("version 9"), std::string::npos);
}

TEST(Snapshot, VtkHasOnePointPerSphere) {
  const auto vtp = snapshot::to_vtp(sample());
  EXPECT_NE(vtp.find("NumberOfPoints=\"2\""), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"radius\""), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"body_id\""), std::string::npos);
  const auto dir = testing_support::scratch("vtk");
  snapshot::VtkSeries series(dir);
  series.add(sample());
  series.add(sample());
  std::ifstream in(series.pvd());
  std::string pvd((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(pvd.find("spheres_000001.vtp"), std::string::npos);
}

TEST(Snapshot, CarriesMaterialColoursAndTheContainerBox) {
  const auto m = compile(simulation(1e-6) + material("A", 1000, 25e6, 0.25) + "colour = [10, 20, 230]\n" +
                         interaction("A", "A", 0.3, 0.5) + sphere_shape("ball", "A", 1e-3) +
                         "[[wall]]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.05, 0.016, 0.08]\nopen = [\"z+\"]\n"
                         "material = \"A\"\n" +
                         particle("ball", 0.01, 0.008, 0.01));
  const auto back = snapshot::decode(snapshot::encode(snapshot::from_state(m, dem::initial_state(m))), "mem");
  ASSERT_TRUE(back.materials[0].has_colour);
  EXPECT_EQ(back.materials[0].colour, (std::array<std::uint8_t, 3>{10, 20, 230}));
  ASSERT_TRUE(back.has_container);
  EXPECT_DOUBLE_EQ(back.container_max[0], 0.05);
  EXPECT_DOUBLE_EQ(back.container_max[1], 0.016);
  EXPECT_DOUBLE_EQ(back.container_min[2], 0.0);
}

// A checkpoint whose checksum is valid but whose indices are not (a body's shape, its first
// sphere, a list partner, a sphere's body), or whose values are not finite, is caught by
// check_state before a step reads it.

TEST(Checkpoint, OutOfRangeIndicesAreFoundBeforeAStep) {
  const auto model = scenario::load_scenario(std::filesystem::path(SEGHEAP_SOURCE_DIR) / "assets/scenarios/validation/pour.toml");
  dem::State state = dem::initial_state(model);
  dem::RunOptions opt;
  opt.duration = 0.01;  // bodies inserted, a neighbour list built
  dem::run(model, state, opt);
  ASSERT_GT(state.n_bodies(), 10u);
  ASSERT_FALSE(state.neighbours.partner.empty());
  EXPECT_EQ(dem::check_state(model, state), "");
  const auto file = testing_support::scratch("checkpoint-indices") / "checkpoint.bin";
  const std::vector<std::pair<std::string, std::function<void(dem::State&)>>> damage = {
      {"shape", [](dem::State& s) { s.body_shape[3] = 99; }},
      {"first sphere", [](dem::State& s) { s.first_sphere[2] = 1 << 30; }},
      {"partner", [](dem::State& s) { s.neighbours.partner[0] = std::int32_t(s.n_spheres() + 5); }},
      {"sphere body", [](dem::State& s) { s.sphere_body[1] = std::int32_t(s.n_bodies()); }},
      {"material", [](dem::State& s) { s.sphere_material[0] = -1; }},
      {"factory", [](dem::State& s) { s.factories.clear(); }},
      // values no step can use (a NaN position reached an int cast in the grid: fuzz finding)
      {"NaN position", [](dem::State& s) { s.sphere_position[4].x() = std::nan(""); }},
      {"infinite velocity", [](dem::State& s) { s.velocity[2].z() = -INFINITY; }},
      {"zero quaternion", [](dem::State& s) { s.orientation[1].coeffs().setZero(); }},
      {"negative radius", [](dem::State& s) { s.sphere_radius[0] = -1e-3; }},
      {"NaN time", [](dem::State& s) { s.time = std::nan(""); }},
      // a wall mask naming a wall the scenario lacks, and wall memory of the wrong size
      {"wall mask", [](dem::State& s) { s.neighbours.wall_mask[0] |= std::uint64_t(1) << 40; }},
      {"wall history", [](dem::State& s) { s.neighbours.wall_history.tangential.pop_back(); }},
  };
  for (const auto& [what, hurt] : damage) {
    dem::State bad = state;
    hurt(bad);
    snapshot::write_checkpoint(file, {}, bad);  // a valid checksum over bad indices
    auto [rec, read] = snapshot::read_checkpoint(file);
    EXPECT_NE(dem::check_state(model, read), "") << what;
  }
}
