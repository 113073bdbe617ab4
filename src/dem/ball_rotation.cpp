#include "dem/ball_rotation.hpp"

#include "dem/rotation_lane.hpp"

// Compiled with -ffp-contract=off (CMakeLists.txt), as contact_batch.cpp: every lane's
// arithmetic that of the scalar code.
namespace dem {
namespace {

[[gnu::always_inline]] inline void rotate(BallRotationBlock& b) {
  const int n = b.n;
#pragma GCC ivdep
  for (int k = 0; k < n; ++k) {
    const double vx = b.vx[k], vy = b.vy[k], vz = b.vz[k];
    const double a2 = (vx * vx + vy * vy) + vz * vz;
    const bool beyond = !(a2 < kSeriesLimit);
    const double c = half_cos_series(a2), s = half_sinc_series(a2);
    double qw = b.qw[k], qx = b.qx[k], qy = b.qy[k], qz = b.qz[k];
    rotate_unit(c, s * vx, s * vy, s * vz, qw, qx, qy, qz);
    b.qw[k] = beyond ? b.qw[k] : qw;
    b.qx[k] = beyond ? b.qx[k] : qx;
    b.qy[k] = beyond ? b.qy[k] : qy;
    b.qz[k] = beyond ? b.qz[k] : qz;
    b.beyond[k] = beyond ? 1.0 : 0.0;
  }
}

// one clone per instruction set; the loader picks the widest the CPU has
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void rotate_clone(BallRotationBlock& b) {
  rotate(b);
}

}  // namespace

void rotate_ball_block(BallRotationBlock& b) { rotate_clone(b); }

}  // namespace dem
