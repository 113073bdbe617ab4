#include <cmath>
#include <gtest/gtest.h>

#include "analysis/repose.hpp"
#include "analysis/snapshot_bodies.hpp"

using analysis::angle_of_repose;

TEST(Repose, TriangleHeapGivesItsFlankAngles) {
  // peak at x = 80 mm, 60 mm high; left flank 35°, right flank 30°, walls at 0 and 200 mm
  std::vector<double> x, h;
  for (double xi = 0.25; xi < 200; xi += 0.5) {
    const double t = xi < 80 ? std::tan(35 * M_PI / 180) : std::tan(30 * M_PI / 180);
    x.push_back(xi);
    h.push_back(std::max(0.0, 60 - t * std::abs(xi - 80)));
  }
  const auto r = angle_of_repose(x, h, 0, 200);
  ASSERT_TRUE(r.left && r.right);
  EXPECT_NEAR(r.left->angle_deg, 35, 0.05);
  EXPECT_NEAR(r.right->angle_deg, 30, 0.05);
  EXPECT_NEAR(r.peak_x_mm, 80, 0.5);
  EXPECT_NEAR(r.peak_height_mm, 60, 0.2);  // sampled every 0.5 mm
}

TEST(Repose, FlatBedHasNoFlank) {
  std::vector<double> x, h;
  for (double xi = 0.5; xi < 100; xi += 1) x.push_back(xi), h.push_back(20);
  const auto r = angle_of_repose(x, h, 0, 100);
  EXPECT_FALSE(r.left);
  EXPECT_FALSE(r.right);
}

// A simple cubic lattice of equal spheres fills π/6 of its cells; the bulk fraction leaves
// out the top layer (centres within a diameter of the surface) and measures that exactly.
TEST(Repose, BulkPackingOfASimpleCubicLatticeIsPiOverSix) {
  analysis::SnapshotBodies sb;
  const double d = 1e-3;
  sb.x_min = 0, sb.x_max = 40 * d, sb.y_min = 0, sb.y_max = 16 * d, sb.floor_z = 0, sb.has_container = true;
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 40; ++i) sb.bodies.push_back({(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d, d / 2, 0});
  const auto r = analysis::snapshot_repose(sb);
  EXPECT_NEAR(r.packing_fraction, M_PI / 6, 1e-9);
  // every other body taken away below the top layer (which keeps the surface) halves it
  analysis::SnapshotBodies half = sb;
  half.bodies.clear();
  for (std::size_t b = 0; b < sb.bodies.size(); ++b)
    if (b % 2 == 0 || sb.bodies[b].z > 11 * d) half.bodies.push_back(sb.bodies[b]);
  EXPECT_NEAR(analysis::snapshot_repose(half).packing_fraction, M_PI / 12, 1e-9);
}
