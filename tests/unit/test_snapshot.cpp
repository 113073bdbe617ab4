#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/hash.hpp"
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

// Format 2 (byte-wise FNV-1a) is still read; format 3 ends in the word-lane checksum, and a
// change to any byte of it is caught.
TEST(Snapshot, ReadsFormatTwoAndChecksFormatThreeByWordLanes) {
  const auto s = sample();
  std::string v3 = snapshot::encode(s);
  std::uint32_t version;
  std::memcpy(&version, v3.data() + 8, 4);
  ASSERT_EQ(version, 3u);
  std::uint64_t stored;
  std::memcpy(&stored, v3.data() + v3.size() - 8, 8);
  EXPECT_EQ(stored, core::fnv1a_lanes(v3.data(), v3.size() - 8));
  std::string v2 = v3.substr(0, v3.size() - 8);
  v2[8] = 2;
  const std::uint64_t h2 = core::fnv1a(v2.data(), v2.size());
  v2.append(reinterpret_cast<const char*>(&h2), 8);
  EXPECT_EQ(snapshot::decode(v2, "v2.snap").bodies[0].position, s.bodies[0].position);
  for (std::size_t at : {std::size_t(20), v3.size() / 2, v3.size() - 9}) {
    std::string bad = v3;
    bad[at] ^= 0x40;
    EXPECT_NE(refusal(bad).find("checksum"), std::string::npos) << at << ": " << refusal(bad);
  }
}

// The lanes by hand: FNV-1a of 8-byte words in four lanes, then the lanes and the tail bytewise.
TEST(Snapshot, WordLaneChecksumAsDocumented) {
  std::string data(70, '\0');
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = char(i * 37 + 11);
  const std::uint64_t basis = 1469598103934665603ull, prime = 1099511628211ull;
  std::uint64_t lanes[4] = {basis, basis ^ 1, basis ^ 2, basis ^ 3};
  for (std::size_t i = 0; i + 32 <= data.size(); i += 32)
    for (int k = 0; k < 4; ++k) {
      std::uint64_t w = 0;
      for (int b = 7; b >= 0; --b) w = w << 8 | static_cast<unsigned char>(data[i + 8 * k + b]);
      lanes[k] = (lanes[k] ^ w) * prime;
    }
  std::string tail;
  for (auto l : lanes)
    for (int b = 0; b < 8; ++b) tail.push_back(char(l >> (8 * b)));
  tail += data.substr(64);
  EXPECT_EQ(core::fnv1a_lanes(data.data(), data.size()), core::fnv1a(tail.data(), tail.size()));
  EXPECT_EQ(core::file_checksum(2, data.data(), data.size()), core::fnv1a(data.data(), data.size()));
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

// The run's wall time over its stretches travels in the checkpoint (format 4); a checkpoint
// of format 3, which has none, reads as not known, with everything else as before.
TEST(Checkpoint, CarriesTheRunsWallTimeAndAnOlderFormatReadsItAsNotKnown) {
  const auto m = compile(simulation(1e-6) + material("A", 1000, 25e6, 0.25) + interaction("A", "A", 0.3, 0.5) +
                         sphere_shape("ball", "A", 5e-4) + particle("ball", 0.01, 0.02, 0.03, 1, 2, 3));
  const dem::State state = dem::initial_state(m);
  const auto file = testing_support::scratch("checkpoint-wall") / "checkpoint.bin";
  snapshot::RunRecord rec;
  rec.scenario_path = "a.toml";
  rec.scenario_text = "x";
  rec.wall_s = 1234.5;
  snapshot::write_checkpoint(file, rec, state);
  auto [back, s1] = snapshot::read_checkpoint(file);
  ASSERT_TRUE(back.wall_s.has_value());
  EXPECT_EQ(*back.wall_s, 1234.5);
  rec.wall_s.reset();
  snapshot::write_checkpoint(file, rec, state);
  EXPECT_FALSE(snapshot::read_checkpoint(file).first.wall_s.has_value());

  // the same checkpoint as format 3 wrote it: no wall field, version 3, its checksum
  rec.wall_s = 1234.5;
  snapshot::write_checkpoint(file, rec, state);
  std::string b;
  {
    std::ifstream in(file, std::ios::binary);
    b.assign(std::istreambuf_iterator<char>(in), {});
  }
  // magic, version, byte order, two strings with their lengths, duration, snapshots, vtk count
  const std::size_t wall_at = 8 + 4 + 4 + (8 + rec.scenario_path.size()) + (8 + rec.scenario_text.size()) + 8 + 4 + 4;
  double stored;
  std::memcpy(&stored, b.data() + wall_at, 8);
  ASSERT_EQ(stored, 1234.5);
  // (and without format 5's per-sphere skins: the state has no list, so its list's fields
  // are all empty, eight zero bytes of length each, and the last eight before the checksum
  // stand for the one format 3 lacks)
  std::string v3 = b.substr(0, wall_at) + b.substr(wall_at + 8, b.size() - 8 - (wall_at + 8) - 8);
  const std::uint32_t three = 3;
  std::memcpy(v3.data() + 8, &three, 4);
  const std::uint64_t sum = core::file_checksum(3, v3.data(), v3.size());
  v3.append(reinterpret_cast<const char*>(&sum), 8);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << v3;
  }
  auto [old, s3] = snapshot::read_checkpoint(file);
  EXPECT_FALSE(old.wall_s.has_value());
  EXPECT_EQ(old.scenario_path, "a.toml");
  EXPECT_EQ(s3.time, state.time);
  EXPECT_EQ(s3.n_bodies(), state.n_bodies());
}
