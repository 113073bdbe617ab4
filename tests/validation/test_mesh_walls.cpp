// Mesh walls: a sphere on a mesh behaves as on a plane, box as mesh = box as planes, one
// contact at a crease, STL in both encodings, the funnel holds or passes a sphere.
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dem/simulation.hpp"
#include "geometry/mesh.hpp"
#include "support/dem_cases.hpp"
#include "support/paths.hpp"

using namespace dem_cases;
using Eigen::Vector3d;

namespace {

// A flat floor z = 0 of n x n squares, each two triangles, diagonals alternating.
geometry::TriangleMesh floor_mesh(double half, int n) {
  geometry::TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.push_back({-half + 2 * half * i / n, -half + 2 * half * j / n, 0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      if ((i + j) % 2) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      }
    }
  m.finalise();
  return m;
}

void write_binary_stl(const std::filesystem::path& p, const geometry::TriangleMesh& m) {
  std::ofstream o(p, std::ios::binary);
  char header[80] = "segheap test";
  o.write(header, 80);
  const std::uint32_t n = m.triangles.size();
  o.write(reinterpret_cast<const char*>(&n), 4);
  for (std::size_t t = 0; t < n; ++t) {
    float rec[12] = {};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) rec[3 + 3 * k + d] = float(m.vertices[m.triangles[t][k]][d]);
    o.write(reinterpret_cast<const char*>(rec), 48);
    const std::uint16_t attr = 0;
    o.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

const double kR = 1e-3;
std::string base_case() {
  return simulation(2e-6, 0, 0, -9.81, 0.1) + material("M", 1000, 25e6, 0.25) + material("W", 1190, 250e6, 0.25) +
         interaction("M", "M", 0.4, 0.5, 0.02, "cdt") + interaction("M", "W", 0.4, 0.5, 0.02, "cdt") +
         sphere_shape("ball", "M", kR);
}

dem::State run_for(const dem::Model& m, double t) {
  dem::State s = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = t;
  dem::run(m, s, o);
  return s;
}

}  // namespace

TEST(MeshWalls, SphereRollingAcrossAMeshFloorBehavesAsOnAPlane) {
  const auto dir = testing_support::scratch("meshfloor");
  const auto floor = floor_mesh(0.03, 12);  // seams every 5 mm, both diagonal directions
  std::ofstream(dir / "floor.stl") << geometry::to_ascii_stl(floor, "floor");
  write_binary_stl(dir / "floor_bin.stl", floor);
  // dropped from 1 mm, bouncing, then rolling across many seams at an angle to them
  const std::string ball = particle("ball", -0.01, -0.004, 2 * kR, 0.15, 0.05, 0, 0, 0, 0);
  const auto on_plane = run_for(compile(base_case() + plane(0, 0, 1, "W") + ball), 0.15);
  for (const char* file : {"floor.stl", "floor_bin.stl"}) {
    const std::string wall = "[[wall]]\ntype = \"mesh\"\nfile = \"" + (dir / file).string() + "\"\nmaterial = \"W\"\n";
    const auto on_mesh = run_for(compile(base_case() + wall + ball), 0.15);
    EXPECT_GT((on_mesh.position[0] - dem::Vec3(-0.01, -0.004, 0)).norm(), 0.01) << "it should have rolled";
    // float32 vertices in the binary file put the floor within 1e-10 m of z = 0
    EXPECT_LT((on_mesh.position[0] - on_plane.position[0]).norm(), 1e-7) << file;
    EXPECT_LT((on_mesh.velocity[0] - on_plane.velocity[0]).norm(), 1e-5) << file;
  }
}

TEST(MeshWalls, BoxAsMeshGivesTheSameAnswerAsBoxAsPlanes) {
  std::string bodies;
  for (int k = 0; k < 6; ++k)
    bodies += particle("ball", 0.003 + 0.0025 * k, 0.004 + 0.0005 * (k % 3), 0.004 + 0.003 * k, 0.2 * (k % 2 ? 1 : -1), 0.1, -0.3);
  auto box = [](bool mesh) {
    return std::string("[[wall]]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.02, 0.008, 0.03]\nopen = [\"z+\"]\n") +
           (mesh ? "mesh = true\n" : "") + "material = \"W\"\n";
  };
  const auto planes = run_for(compile(base_case() + box(false) + bodies), 0.2);
  const auto mesh = run_for(compile(base_case() + box(true) + bodies), 0.2);
  double worst = 0;
  for (std::size_t b = 0; b < planes.n_bodies(); ++b) worst = std::max(worst, (planes.position[b] - mesh.position[b]).norm());
  EXPECT_LT(worst, 1e-9);
}

TEST(MeshWalls, ACreaseIsOneContact) {
  // a ridge along y at x = 0, z = 0: two facets sloping down at 30°; a sphere dropped onto
  // the ridge touches the edge only, once
  geometry::TriangleMesh roof;
  const double s = 0.01, h = s * std::tan(M_PI / 6);
  roof.vertices = {{0, -s, 0}, {0, s, 0}, {-s, -s, -h}, {-s, s, -h}, {s, -s, -h}, {s, s, -h}};
  roof.triangles = {{0, 1, 3}, {0, 3, 2}, {0, 4, 5}, {0, 5, 1}};
  roof.finalise();
  const auto dir = testing_support::scratch("roof");
  std::ofstream(dir / "roof.stl") << geometry::to_ascii_stl(roof, "roof");
  const double v = 0.2, e = 0.4;
  const auto m = compile(simulation(1e-7, 0, 0, 0, 0.1) + material("M", 1000, 25e6, 0.25) + material("W", 1190, 250e6, 0.25) +
                         interaction("M", "M", e, 0.0) + interaction("M", "W", e, 0.0) + sphere_shape("ball", "M", kR) +
                         "[[wall]]\ntype = \"mesh\"\nfile = \"" + (dir / "roof.stl").string() + "\"\nmaterial = \"W\"\n" +
                         particle("ball", 0, 0.001, kR + 1e-7, 0, 0, -v));
  dem::State st = dem::initial_state(m);
  dem::compute_forces(m, st);
  int most = 0;
  bool met = false;
  for (int k = 0; k < 400000; ++k) {
    const int c = dem::step(m, st).contacts;
    most = std::max(most, c);
    if (c) met = true;
    else if (met) break;
  }
  EXPECT_EQ(most, 1);
  EXPECT_NEAR(st.velocity[0].z(), e * v, 0.02 * e * v);  // a single Hertz contact's rebound
  EXPECT_NEAR(st.velocity[0].x(), 0.0, 1e-9);
}

TEST(MeshWalls, FunnelHoldsABigSphereAndPassesASmallOne) {
  const std::string funnel =
      "[[wall]]\ntype = \"funnel\"\ntop_diameter = 0.02\noutlet_diameter = 0.003\nheight = 0.015\n"
      "outlet_centre = [0.0, 0.0, 0.02]\npipe_length = 0.005\nmaterial = \"W\"\n";
  const std::string text = simulation(2e-6, 0, 0, -9.81, 0.05) + material("M", 1000, 25e6, 0.25) +
                           material("W", 1190, 250e6, 0.25) + interaction("M", "M", 0.4, 0.3) + interaction("M", "W", 0.4, 0.3) +
                           sphere_shape("big", "M", 2.5e-3) + sphere_shape("small", "M", 0.8e-3) + funnel;
  const auto held = run_for(compile(text + particle("big", 0.002, 0, 0.03)), 0.3);
  EXPECT_GT(held.position[0].z(), 0.02) << "a 5 mm sphere cannot pass a 3 mm outlet";
  EXPECT_LT(held.velocity[0].norm(), 1e-3);
  const auto passed = run_for(compile(text + particle("small", 0.002, 0, 0.03)), 0.3);
  EXPECT_LT(passed.position[0].z(), 0.015) << "a 1.6 mm sphere falls through";
}

TEST(MeshWalls, StlErrorsAreClear) {
  const auto dir = testing_support::scratch("badstl");
  write_binary_stl(dir / "full.stl", floor_mesh(0.01, 2));
  std::ifstream in(dir / "full.stl", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(dir / "cut.stl", std::ios::binary) << bytes.substr(0, bytes.size() - 30);
  std::ofstream(dir / "ascii.stl") << "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n";
  auto msg = [&](const char* f) {
    try {
      geometry::load_stl(dir / f);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  EXPECT_NE(msg("cut.stl").find("truncated binary STL"), std::string::npos) << msg("cut.stl");
  EXPECT_NE(msg("ascii.stl").find("ASCII STL"), std::string::npos) << msg("ascii.stl");
  EXPECT_NE(msg("none.stl").find("no such STL file"), std::string::npos);
  const auto m = geometry::load_stl(dir / "full.stl");
  EXPECT_EQ(m.triangles.size(), 8u);
  EXPECT_EQ(m.n_facets, 1);
}
