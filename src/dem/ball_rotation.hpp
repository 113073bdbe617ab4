// The drift's rotation of single-sphere bodies a block at a time, in SIMD lanes: each body's
// q ← unit(r q), r the rotation by its ω dt. Per body it is a chain of dependent
// multiplications; the scalar loop took ~125 instructions a body (callgrind), a block's
// columns a few per body, plus the copies in and out.
#pragma once
#include <cstdint>

namespace dem {

struct BallRotationBlock {
  static constexpr int kSize = 64;
  int n = 0;
  std::int64_t body[kSize];
  // in: the rotation vector ω dt; in and out: the orientation
  alignas(64) double vx[kSize], vy[kSize], vz[kSize];
  alignas(64) double qw[kSize], qx[kSize], qy[kSize], qz[kSize];
  // out: 1 where θ² = |ω dt|² is beyond the series' range (rotation_lane.hpp): that lane's
  // orientation is left as it was, for the caller's trigonometric form
  alignas(64) double beyond[kSize];
};

// Rotates lanes [0, b.n) of the block: the same arithmetic in every lane and instruction set
// (no fused multiply-add), so the result is the scalar code's to the bit.
void rotate_ball_block(BallRotationBlock& b);

}  // namespace dem
