#include "dem/ball_drift.hpp"

// Compiled with -ffp-contract=off (CMakeLists.txt), as contact_batch.cpp: every lane's
// arithmetic that of the scalar code.
namespace dem {
namespace {

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void drift_clone(
    const BallRun& run, const double* __restrict force, const double* __restrict torque, double* __restrict velocity,
    double* __restrict position, double* __restrict momentum, double* __restrict omega,
    double* __restrict sphere_position, double dt, double half) {
  const std::size_t n = run.n;
  const double *const inv_m = run.inv_mass, *const inv_i = run.inv_inertia, *const g = run.gravity;
  for (std::size_t k = 0; k < n; ++k) {
    const double v = velocity[k] + (force[k] * inv_m[k] + g[k]) * half;
    const double l = momentum[k] + torque[k] * half;
    const double x = position[k] + v * dt;
    velocity[k] = v;
    position[k] = x;
    momentum[k] = l;
    omega[k] = l * inv_i[k];
    sphere_position[k] = x;
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void kick_clone(
    const BallRun& run, const double* __restrict sphere_force, const double* __restrict sphere_torque,
    double* __restrict force, double* __restrict torque, double* __restrict velocity,
    double* __restrict momentum, double* __restrict omega, double kick) {
  const std::size_t n = run.n;
  const double *const mass = run.mass, *const inv_i = run.inv_inertia, *const g = run.gravity;
  if (!(kick > 0)) {
    for (std::size_t k = 0; k < n; ++k) force[k] = sphere_force[k], torque[k] = sphere_torque[k];
    return;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double f = sphere_force[k], t = sphere_torque[k];
    force[k] = f;
    torque[k] = t;
    velocity[k] += (f / mass[k] + g[k]) * kick;
    const double l = momentum[k] + t * kick;
    momentum[k] = l;
    omega[k] = l * inv_i[k];
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) BallCheckNotes check_clone(
    std::size_t balls, const double* __restrict x, const BallChecks& c) {
  int moved = 0, out = 0;
  const double* const at = c.at_build;
  if (at && c.half_skin) {
    const double* const h = c.half_skin;
    for (std::size_t b = 0; b < balls; ++b) {
      const double dx = x[3 * b] - at[3 * b], dy = x[3 * b + 1] - at[3 * b + 1], dz = x[3 * b + 2] - at[3 * b + 2];
      moved |= int((dx * dx + dy * dy) + dz * dz > h[b] * h[b]);
    }
  } else if (at) {
    const double moved2 = c.moved2;
    for (std::size_t b = 0; b < balls; ++b) {
      const double dx = x[3 * b] - at[3 * b], dy = x[3 * b + 1] - at[3 * b + 1], dz = x[3 * b + 2] - at[3 * b + 2];
      moved |= int((dx * dx + dy * dy) + dz * dz > moved2);
    }
  }
  // (each comparison evaluated, no branch: a NaN fails them all, so it counts as outside)
  const double lx = c.lo[0], ly = c.lo[1], lz = c.lo[2], hx = c.hi[0], hy = c.hi[1], hz = c.hi[2];
  for (std::size_t b = 0; b < balls; ++b) {
    const double px = x[3 * b], py = x[3 * b + 1], pz = x[3 * b + 2];
    out |= 1 - (int(px >= lx) & int(px <= hx) & int(py >= ly) & int(py <= hy) & int(pz >= lz) & int(pz <= hz));
  }
  return {moved != 0, out != 0};
}

}  // namespace

BallCheckNotes check_ball_run(std::size_t balls, const double* position, const BallChecks& checks) {
  return check_clone(balls, position, checks);
}

void drift_ball_run(const BallRun& run, const BallDriftColumns& c, double dt, double half) {
  drift_clone(run, c.force, c.torque, c.velocity, c.position, c.momentum, c.omega, c.sphere_position, dt, half);
}

void kick_ball_run(const BallRun& run, const BallKickColumns& c, double kick) {
  kick_clone(run, c.sphere_force, c.sphere_torque, c.force, c.torque, c.velocity, c.momentum, c.omega, kick);
}

}  // namespace dem
