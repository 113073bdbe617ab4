// The batched free rotation of clumps (clump_rotation.hpp): every lane, wherever it falls in
// the block, gives free_rotor's bits (free_rotor.hpp) for the orientation and the body-frame
// momentum; a lane whose sub-rotations leave the series' range is flagged and left as it
// was (the step then turns that body with free_rotor: tests/validation/test_clumps.cpp).
#include <gtest/gtest.h>

#include <random>

#include "dem/clump_rotation.hpp"
#include "dem/free_rotor.hpp"
#include "support/bits.hpp"

namespace {

using test_bits::same_bits;

TEST(ClumpRotation, LanesMatchTheScalarRotorToTheBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), pos(0.5, 2);
  const double dt = 2e-6;
  dem::ClumpRotationBlock b;
  b.n = 61;  // not a multiple of any vector width: the loop's tail too
  dem::Quat want_q[61];
  dem::Vec3 want_p[61];
  for (int k = 0; k < b.n; ++k) {
    // inverse moments of a small clump, 1/kg m²; momentum for spins up to ~3,000 rad/s
    const dem::Vec3 inv(pos(rng) * 1e9, pos(rng) * 1e9, pos(rng) * 1e9);
    const dem::Vec3 l = 3e-6 * (k + 1) / b.n * dem::Vec3(u(rng), u(rng), u(rng));
    dem::Quat q = dem::Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
    b.ix[k] = inv.x(), b.iy[k] = inv.y(), b.iz[k] = inv.z();
    b.lx[k] = l.x(), b.ly[k] = l.y(), b.lz[k] = l.z();
    b.qw[k] = q.w(), b.qx[k] = q.x(), b.qy[k] = q.y(), b.qz[k] = q.z();
    want_p[k] = dem::free_rotor(inv, l, q, dt);
    want_q[k] = q;
  }
  dem::rotate_clump_block(b, dt);
  for (int k = 0; k < b.n; ++k) {
    ASSERT_EQ(b.beyond[k], 0.0) << k;
    EXPECT_TRUE(same_bits(b.qw[k], want_q[k].w()) && same_bits(b.qx[k], want_q[k].x()) && same_bits(b.qy[k], want_q[k].y()) &&
                same_bits(b.qz[k], want_q[k].z()))
        << "lane " << k;
    EXPECT_TRUE(same_bits(b.px[k], want_p[k].x()) && same_bits(b.py[k], want_p[k].y()) && same_bits(b.pz[k], want_p[k].z()))
        << "lane " << k;
  }
}

TEST(ClumpRotation, LaneBeyondTheSeriesIsFlaggedAndLeftAlone) {
  dem::ClumpRotationBlock b;
  b.n = 3;
  // θ = (dt / 2) π_x / I_x: 2e-3, 2e-2 (θ² = 4e-4, beyond the series), 2e-3 rad
  const double lx[3] = {1e-6, 1e-5, 1e-6};
  for (int k = 0; k < 3; ++k) {
    b.ix[k] = b.iy[k] = b.iz[k] = 2e9;
    b.lx[k] = lx[k], b.ly[k] = 0, b.lz[k] = 0;
    b.qw[k] = 1, b.qx[k] = 0, b.qy[k] = 0, b.qz[k] = 0;
  }
  dem::rotate_clump_block(b, 2e-6);
  EXPECT_EQ(b.beyond[0], 0.0);
  EXPECT_EQ(b.beyond[1], 1.0);
  EXPECT_EQ(b.beyond[2], 0.0);
  EXPECT_EQ(b.qw[1], 1.0);
  EXPECT_EQ(b.qx[1], 0.0);
  EXPECT_NEAR(b.qx[2], std::sin(2e-3), 1e-15);  // about x by 4e-3 rad in all: half angle 2e-3
}

}  // namespace
