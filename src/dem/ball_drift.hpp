// The step's per-ball arithmetic on runs of balls whose sphere is numbered as its body (a
// model of balls only), on the flat x, y, z columns, in SIMD lanes: the first half kick and
// the move, the neighbour-list and domain checks, and the second half kick. Each element's operations are the scalar loop's, in
// the same order and without fused multiply-add, so the result is the same to the bit in
// every instruction set. The scalar loops (step.cpp) did them one ball and one component at
// a time, with the per-ball factors loaded for each (a fifth of the bench pour's step).
#pragma once
#include <cstddef>

namespace dem {

// The bodies of one run, as the columns' x, y, z doubles from the run's first ball; the
// factors per double (each ball's repeated three times), and gravity's x, y, z repeated.
struct BallRun {
  static constexpr int kBalls = 256;
  std::size_t n = 0;  // doubles: 3 per ball
  // what the factors hold (step.cpp, fill_factors): one shape's (and mass's) for `filled`
  // doubles, or (uniform_shape -1) a mix
  int uniform_shape = -1;
  double uniform_mass = 0;
  std::size_t filled = 0;
  alignas(64) double inv_mass[3 * kBalls];  // the drift's (the shape's 1 / m)
  alignas(64) double mass[3 * kBalls];      // the second kick's (the body's m)
  alignas(64) double inv_inertia[3 * kBalls];
  alignas(64) double gravity[3 * kBalls];
};

struct BallDriftColumns {
  const double *force, *torque;
  double *velocity, *position, *momentum, *omega, *sphere_position;
};

// v += (F inv_m + g) half; L += T half; x += v dt; ω = L inv_i; the sphere's centre = x.
void drift_ball_run(const BallRun& run, const BallDriftColumns& c, double dt, double half);

// What the drift checks on a run's balls at their new centres (x, y, z a ball): whether one
// has moved from where the list was built (at_build, not null) by more than sqrt(moved2), or
// with per-sphere skins (half_skin not null) its own half skin, and whether one is outside
// the domain [lo, hi] (or not finite).
struct BallChecks {
  const double* at_build = nullptr;
  const double* half_skin = nullptr;
  double moved2 = 0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
};
struct BallCheckNotes {
  bool moved_far = false, leaving = false;
};
BallCheckNotes check_ball_run(std::size_t balls, const double* position, const BallChecks& checks);

struct BallKickColumns {
  const double *sphere_force, *sphere_torque;
  double *force, *torque, *velocity, *momentum, *omega;
};

// The body's sums are its sphere's; with kick > 0: v += (F / m + g) kick; L += T kick;
// ω = L inv_i.
void kick_ball_run(const BallRun& run, const BallKickColumns& c, double kick);

}  // namespace dem
