// The rotation of a quaternion by a small rotation vector, on plain doubles: shared by the
// step's scalar code (step.cpp) and the batched rotation of single-sphere bodies
// (ball_rotation.cpp, compiled for several instruction sets), which must agree to the bit.
#pragma once

namespace dem {

// Taylor coefficients of cos(θ/2) and sin(θ/2)/θ as multipliers: without -ffast-math a
// division by a constant stays a division, and these sit in the rotor's dependency chain.
constexpr double kInv8 = 1.0 / 8, kInv48 = 1.0 / 48, kInv384 = 1.0 / 384, kInv3840 = 1.0 / 3840;
// Below θ² = 1e-4 (θ = 0.01 rad: a sphere spinning at 5,000 rad/s for 2 µs) the series to
// fourth order is exact to double rounding (the first term left out, θ⁶/46080, is under
// 2.2e-17); above it the trigonometric form (step.cpp).
constexpr double kSeriesLimit = 1e-4;

// cos(θ/2) and sin(θ/2)/θ from a2 = θ² < kSeriesLimit
[[gnu::always_inline]] inline double half_cos_series(double a2) { return 1 - a2 * kInv8 + a2 * a2 * kInv384; }
[[gnu::always_inline]] inline double half_sinc_series(double a2) { return 0.5 - a2 * kInv48 + a2 * a2 * kInv3840; }

// The factor that scales (w, x, y, z) back to unit length by one Newton step for 1/|q|,
// (3 - |q|²) / 2: a quaternion kept within rounding of unit length comes back exact to
// rounding, with no square root or division. The sum is in Eigen's squaredNorm order,
// (x² + z²) + (y² + w²).
[[gnu::always_inline]] inline double unit_scale(double w, double x, double y, double z) {
  return 1.5 - 0.5 * ((x * x + z * z) + (y * y + w * w));
}

// q ← unit(r q) for the rotor r = (c, u), the product written out per component.
[[gnu::always_inline]] inline void rotate_unit(double c, double ux, double uy, double uz, double& qw, double& qx,
                                               double& qy, double& qz) {
  const double w = c * qw - (ux * qx + uy * qy + uz * qz), x = c * qx + qw * ux + (uy * qz - uz * qy),
               y = c * qy + qw * uy + (uz * qx - ux * qz), z = c * qz + qw * uz + (ux * qy - uy * qx);
  const double k = unit_scale(w, x, y, z);
  qw = k * w, qx = k * x, qy = k * y, qz = k * z;
}

}  // namespace dem
