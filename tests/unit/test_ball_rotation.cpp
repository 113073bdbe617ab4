// The batched rotation of single-sphere bodies (ball_rotation.hpp): every lane, wherever it
// falls in the block, gives the scalar formula's bits (rotation_lane.hpp); it agrees with the
// exact rotation by the angle; a lane beyond the series' range is flagged and left as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem/ball_rotation.hpp"
#include "dem/model.hpp"
#include "dem/rotation_lane.hpp"
#include "support/bits.hpp"

namespace {

using test_bits::same_bits;

TEST(BallRotation, LanesMatchTheScalarFormulaToTheBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  dem::BallRotationBlock b;
  b.n = 61;  // not a multiple of any vector width: the loop's tail too
  double want[61][4];
  for (int k = 0; k < b.n; ++k) {
    const double scale = 1e-3 * (k + 1) / b.n;  // |v| up to ~1.7e-3 rad, inside the series' range
    b.vx[k] = scale * u(rng), b.vy[k] = scale * u(rng), b.vz[k] = scale * u(rng);
    const dem::Quat q = dem::Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
    b.qw[k] = q.w(), b.qx[k] = q.x(), b.qy[k] = q.y(), b.qz[k] = q.z();
    const double a2 = (b.vx[k] * b.vx[k] + b.vy[k] * b.vy[k]) + b.vz[k] * b.vz[k];
    const double c = dem::half_cos_series(a2), s = dem::half_sinc_series(a2);
    double w = q.w(), x = q.x(), y = q.y(), z = q.z();
    dem::rotate_unit(c, s * b.vx[k], s * b.vy[k], s * b.vz[k], w, x, y, z);
    want[k][0] = w, want[k][1] = x, want[k][2] = y, want[k][3] = z;
  }
  const dem::BallRotationBlock before = b;
  dem::rotate_ball_block(b);
  for (int k = 0; k < b.n; ++k) {
    EXPECT_EQ(b.beyond[k], 0.0) << k;
    EXPECT_TRUE(same_bits(b.qw[k], want[k][0]) && same_bits(b.qx[k], want[k][1]) && same_bits(b.qy[k], want[k][2]) &&
                same_bits(b.qz[k], want[k][3]))
        << "lane " << k;
    // and it is the rotation by the angle |v| about v, to rounding
    const dem::Vec3 v(before.vx[k], before.vy[k], before.vz[k]);
    const dem::Quat exact = (dem::Quat(Eigen::AngleAxisd(v.norm(), v.normalized())) *
                             dem::Quat(before.qw[k], before.qx[k], before.qy[k], before.qz[k]));
    const dem::Quat got(b.qw[k], b.qx[k], b.qy[k], b.qz[k]);
    EXPECT_NEAR(std::abs(got.dot(exact)), 1.0, 1e-15) << k;
    EXPECT_NEAR(got.norm(), 1.0, 1e-15) << k;
  }
}

TEST(BallRotation, LaneBeyondTheSeriesIsFlaggedAndLeftAlone) {
  dem::BallRotationBlock b;
  b.n = 3;
  const double v[3] = {1e-4, 0.02, 1e-3};  // θ = 0.02 rad: θ² = 4e-4 is beyond the series
  for (int k = 0; k < 3; ++k) {
    b.vx[k] = v[k], b.vy[k] = 0, b.vz[k] = 0;
    b.qw[k] = 1, b.qx[k] = 0, b.qy[k] = 0, b.qz[k] = 0;
  }
  dem::rotate_ball_block(b);
  EXPECT_EQ(b.beyond[0], 0.0);
  EXPECT_EQ(b.beyond[1], 1.0);
  EXPECT_EQ(b.beyond[2], 0.0);
  EXPECT_EQ(b.qw[1], 1.0);
  EXPECT_EQ(b.qx[1], 0.0);
  EXPECT_NEAR(b.qx[2], std::sin(0.5e-3), 1e-18);  // the half angle about x
}

}  // namespace
