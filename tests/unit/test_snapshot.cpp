#include <fstream>
#include <gtest/gtest.h>

#include "core/error.hpp"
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
