#include "dem/clump_rotation.hpp"

#include "dem/rotation_lane.hpp"

// Compiled with -ffp-contract=off (CMakeLists.txt), as ball_rotation.cpp: every lane's
// arithmetic that of the scalar code (step.cpp's free_rotor, with Eigen's quaternion-vector
// product written out).
namespace dem {
namespace {

// One sub-rotation of free_rotor: by θ = h π_a / I_a about body axis a, (u, v) the other two
// in cyclic order; π ← r⁻¹ π and q ← q r. Notes in `beyond` whether θ² leaves the series.
[[gnu::always_inline]] inline void rotate_about(double h, double inv_a, double& pa, double& pu, double& pv, double& w, double& xa,
                                                double& xu, double& xv, bool& beyond) {
  const double theta = h * pa * inv_a, a2 = theta * theta;
  beyond = beyond || !(a2 < kSeriesLimit);
  const double c = half_cos_series(a2), sn = theta * half_sinc_series(a2);
  const double cos_t = c * c - sn * sn, sin_t = 2 * c * sn, u0 = pu, v0 = pv;
  pu = cos_t * u0 + sin_t * v0;
  pv = cos_t * v0 - sin_t * u0;
  const double a0 = xa, b0 = xu, d0 = xv;
  xa = w * sn + c * a0;
  xu = c * b0 + sn * d0;
  xv = c * d0 - sn * b0;
  w = w * c - sn * a0;
}

[[gnu::always_inline]] inline void rotate(ClumpRotationBlock& b, double dt) {
  const int n = b.n;
  const double half = dt / 2;
#pragma GCC ivdep
  for (int k = 0; k < n; ++k) {
    double w = b.qw[k], x = b.qx[k], y = b.qy[k], z = b.qz[k];
    // π = conj(q) L, as Eigen's quaternion-vector product: L + w uv + u × uv, uv = 2 (u × L)
    const double ux = -x, uy = -y, uz = -z, lx = b.lx[k], ly = b.ly[k], lz = b.lz[k];
    double vx = uy * lz - uz * ly, vy = uz * lx - ux * lz, vz = ux * ly - uy * lx;
    vx = vx + vx, vy = vy + vy, vz = vz + vz;
    double px = (lx + w * vx) + (uy * vz - uz * vy);
    double py = (ly + w * vy) + (uz * vx - ux * vz);
    double pz = (lz + w * vz) + (ux * vy - uy * vx);
    bool beyond = false;
    rotate_about(half, b.ix[k], px, py, pz, w, x, y, z, beyond);
    rotate_about(half, b.iy[k], py, pz, px, w, y, z, x, beyond);
    rotate_about(dt, b.iz[k], pz, px, py, w, z, x, y, beyond);
    rotate_about(half, b.iy[k], py, pz, px, w, y, z, x, beyond);
    rotate_about(half, b.ix[k], px, py, pz, w, x, y, z, beyond);
    const double s = unit_scale(w, x, y, z);
    b.qw[k] = beyond ? b.qw[k] : s * w;
    b.qx[k] = beyond ? b.qx[k] : s * x;
    b.qy[k] = beyond ? b.qy[k] : s * y;
    b.qz[k] = beyond ? b.qz[k] : s * z;
    b.px[k] = px, b.py[k] = py, b.pz[k] = pz;
    b.beyond[k] = beyond ? 1.0 : 0.0;
  }
}

// one clone per instruction set; the loader picks the widest the CPU has
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void rotate_clone(ClumpRotationBlock& b, double dt) {
  rotate(b, dt);
}

}  // namespace

void rotate_clump_block(ClumpRotationBlock& b, double dt) { rotate_clone(b, dt); }

}  // namespace dem
