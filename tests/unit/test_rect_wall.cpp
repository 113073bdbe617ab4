// Distance to a rectangle wall (model.hpp, gap_to): over the face, beyond an edge, beyond a
// corner and on the face, against answers worked out by hand (3-4-5 triangles).
#include <gtest/gtest.h>

#include "dem/model.hpp"

namespace {

// a 2 x 1 rectangle (half sizes 1 and 0.5) tilted so that no axis is a coordinate axis
dem::RectWall tilted_rect() {
  dem::RectWall w;
  const dem::Quat q(Eigen::AngleAxisd(0.7, dem::Vec3(1, 2, 3).normalized()));
  w.centre = dem::Vec3(0.1, -0.2, 0.3);
  w.u = q * dem::Vec3::UnitX();
  w.v = q * dem::Vec3::UnitY();
  w.normal = w.u.cross(w.v);
  w.half_u = 1.0;
  w.half_v = 0.5;
  return w;
}

void expect_vec_near(const dem::Vec3& a, const dem::Vec3& b) { EXPECT_LT((a - b).norm(), 1e-12) << a.transpose() << " vs " << b.transpose(); }

TEST(RectWall, OverTheFaceTheDistanceIsAlongTheNormalOnEitherSide) {
  const dem::RectWall w = tilted_rect();
  const dem::Vec3 above = w.centre + 0.9 * w.u - 0.4 * w.v + 0.3 * w.normal;
  const dem::RectGap g = dem::gap_to(w, above);
  EXPECT_NEAR(g.distance, 0.3, 1e-12);
  expect_vec_near(g.direction, w.normal);
  const dem::RectGap below = dem::gap_to(w, w.centre - 0.2 * w.normal);
  EXPECT_NEAR(below.distance, 0.2, 1e-12);
  expect_vec_near(below.direction, -w.normal);
}

TEST(RectWall, BeyondAnEdgeOrACornerTheDistanceIsToTheRim) {
  const dem::RectWall w = tilted_rect();
  // 0.3 past the u edge, 0.4 above the plane: 0.5 from the edge
  const dem::RectGap edge = dem::gap_to(w, w.centre + 1.3 * w.u + 0.1 * w.v + 0.4 * w.normal);
  EXPECT_NEAR(edge.distance, 0.5, 1e-12);
  expect_vec_near(edge.direction, (0.3 * w.u + 0.4 * w.normal) / 0.5);
  // 0.3 past the u edge and 0.4 past the v edge, in the plane: 0.5 from the corner
  const dem::RectGap corner = dem::gap_to(w, w.centre - 1.3 * w.u - 0.9 * w.v);
  EXPECT_NEAR(corner.distance, 0.5, 1e-12);
  expect_vec_near(corner.direction, (-0.3 * w.u - 0.4 * w.v) / 0.5);
}

TEST(RectWall, OnTheFaceTheDirectionIsTheNormal) {
  const dem::RectWall w = tilted_rect();
  const dem::RectGap g = dem::gap_to(w, w.centre);
  EXPECT_EQ(g.distance, 0.0);
  expect_vec_near(g.direction, w.normal);
}

}  // namespace
