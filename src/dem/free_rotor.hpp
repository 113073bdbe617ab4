// The scalar rotations of the drift, on Eigen types: the half-angle factors of a rotation,
// a quaternion scaled back to unit length, and the free rotor of a body with unequal
// principal moments. step.cpp uses them; clump_rotation.cpp computes free_rotor in SIMD lanes
// and must agree with it to the bit (tests/unit/test_clump_rotation.cpp).
#pragma once
#include <cmath>

#include "dem/model.hpp"
#include "dem/rotation_lane.hpp"

namespace dem {

// cos(θ/2) and sin(θ/2)/θ of an angle given as a2 = θ²: the series below kSeriesLimit
// (rotation_lane.hpp), the trigonometric form above.
struct HalfAngle {
  double c, k;
};
[[gnu::always_inline]] inline HalfAngle half_angle(double a2) {
  if (a2 < kSeriesLimit) [[likely]]
    return {half_cos_series(a2), half_sinc_series(a2)};
  const double a = std::sqrt(a2);
  return {std::cos(a / 2), std::sin(a / 2) / a};
}

// (w, x, y, z) scaled back to unit length (rotation_lane.hpp). Takes the components, not a
// Quat: storing them into a Quat and loading them back in pairs for the norm stalls on store
// forwarding (a third of the drift's time in perf).
[[gnu::always_inline]] inline Quat unit(double w, double x, double y, double z) {
  const double k = unit_scale(w, x, y, z);
  return Quat(k * w, k * x, k * y, k * z);
}
[[gnu::always_inline]] inline Quat unit(const Quat& q) { return unit(q.w(), q.x(), q.y(), q.z()); }

// Rotates a body (orientation q, world angular momentum L fixed) freely for dt by the
// symmetric splitting X(h/2) Y(h/2) Z(h) Y(h/2) X(h/2) about its principal axes; returns
// the body-frame angular momentum at the end. Each sub-rotation turns about one body axis,
// so it is written out: a 2-D rotation of the momentum and a sparse quaternion product
// (half the multiplications of the general ones, and no division in the chain).
inline Vec3 free_rotor(const Vec3& inv_inertia, const Vec3& world_l, Quat& q, double dt) {
  Vec3 pi = q.conjugate() * world_l;  // body-frame momentum
  double w = q.w();
  Vec3 x = q.vec();
  auto rotate_about = [&](int a, double h) {
    // r = (c, sn e_a), the rotation by theta about axis a; (u, v) the other two, cyclic
    const double theta = h * pi[a] * inv_inertia[a];
    const HalfAngle half = half_angle(theta * theta);
    const double c = half.c, sn = theta * half.k;
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    // π ← r⁻¹ π: by -theta about a
    const double cos_t = c * c - sn * sn, sin_t = 2 * c * sn, pu = pi[u], pv = pi[v];
    pi[u] = cos_t * pu + sin_t * pv;
    pi[v] = cos_t * pv - sin_t * pu;
    // q ← q r
    const double xa = x[a], xu = x[u], xv = x[v];
    x[a] = w * sn + c * xa;
    x[u] = c * xu + sn * xv;
    x[v] = c * xv - sn * xu;
    w = w * c - sn * xa;
  };
  rotate_about(0, dt / 2);
  rotate_about(1, dt / 2);
  rotate_about(2, dt);
  rotate_about(1, dt / 2);
  rotate_about(0, dt / 2);
  q = unit(w, x.x(), x.y(), x.z());
  return pi;
}

}  // namespace dem
