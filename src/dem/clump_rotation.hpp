// The drift's free rotation of bodies with unequal principal moments (clumps), a block at a
// time in SIMD lanes: per body the splitting X(h/2) Y(h/2) Z(h) Y(h/2) X(h/2) of step.cpp's
// free_rotor, a chain of five dependent sub-rotations that took a fifth of a clump pour's
// time one body at a time (perf, bench/scenarios/clumps.toml).
#pragma once
#include <cstdint>

namespace dem {

struct ClumpRotationBlock {
  static constexpr int kSize = 64;
  int n = 0;
  std::int64_t body[kSize];
  // in: the body's inverse principal moments and its world-frame angular momentum
  alignas(64) double ix[kSize], iy[kSize], iz[kSize];
  alignas(64) double lx[kSize], ly[kSize], lz[kSize];
  // in and out: the orientation (principal frame to world)
  alignas(64) double qw[kSize], qx[kSize], qy[kSize], qz[kSize];
  // out: the body-frame angular momentum at the end of the step
  alignas(64) double px[kSize], py[kSize], pz[kSize];
  // out: 1 where a sub-rotation's angle is beyond the series' range (rotation_lane.hpp): that
  // lane's orientation is left as it was, for the caller's scalar rotor
  alignas(64) double beyond[kSize];
};

// Rotates lanes [0, b.n) of the block freely for dt: free_rotor's arithmetic in every lane
// and instruction set (no fused multiply-add), so the result is the scalar code's to the bit.
void rotate_clump_block(ClumpRotationBlock& b, double dt);

}  // namespace dem
