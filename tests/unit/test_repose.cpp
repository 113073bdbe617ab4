#include <cmath>
#include <gtest/gtest.h>

#include "analysis/repose.hpp"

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
