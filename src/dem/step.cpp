#include "dem/step.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <omp.h>
#include <sstream>

#include "core/error.hpp"
#include "dem/contact_batch.hpp"
#include "dem/contact_law.hpp"
#include "dem/factory.hpp"
#include "dem/mesh_contacts.hpp"
#include "dem/ball_drift.hpp"
#include "dem/ball_rotation.hpp"
#include "dem/clump_rotation.hpp"
#include "dem/free_rotor.hpp"
#include "dem/neighbours.hpp"
#include "dem/rotation_lane.hpp"
#include "dem/team.hpp"

namespace dem {
namespace {

// The rotation by the rotation vector v (angle |v|).
[[gnu::always_inline]] inline Quat rotation_by(const Vec3& v) {
  const HalfAngle h = half_angle(v.squaredNorm());
  return Quat(h.c, h.k * v.x(), h.k * v.y(), h.k * v.z());
}

// The columns the drift of a ball reads and writes, as doubles (x, y, z per body; a
// quaternion's x, y, z, w) in locals: Eigen's stores may alias any memory, so through Eigen
// the compiler loads every array's address again after every store, and copies vectors
// through the stack. A double store cannot alias a pointer.
struct BallColumns {
  const double *force, *torque, *at_build;
  double *velocity, *position, *momentum, *omega, *sphere_position, *orientation;
  const std::int32_t* first_sphere;
  explicit BallColumns(State& s)
      : force(s.force.data()->data()), torque(s.torque.data()->data()),
        at_build(s.neighbours.position_at_build.empty() ? nullptr : s.neighbours.position_at_build.data()->data()),
        velocity(s.velocity.data()->data()), position(s.position.data()->data()),
        momentum(s.angular_momentum.data()->data()), omega(s.angular_velocity.data()->data()),
        sphere_position(s.sphere_position.data()->data()), orientation(s.orientation.data()->coeffs().data()),
        first_sphere(s.first_sphere.data()) {}
};

// q ← unit(r q), r the exact rotation by the drift's constant ω for dt: the scalar form of
// rotate_ball_block's lanes, for the angles beyond the series.
[[gnu::always_inline]] inline void rotate_ball(const BallColumns& c, std::int64_t b, double dt) {
  const std::size_t o = 3 * std::size_t(b);
  double* const q = c.orientation + 4 * std::size_t(b);  // x, y, z, w
  const Quat r = rotation_by(Vec3(c.omega[o] * dt, c.omega[o + 1] * dt, c.omega[o + 2] * dt));
  rotate_unit(r.w(), r.x(), r.y(), r.z(), q[3], q[0], q[1], q[2]);
}

// Whether the point p[0..2] is inside the domain box; false for a NaN too (every comparison
// with it fails), so one test stands for "left, or not finite".
[[gnu::always_inline]] inline bool inside(const double* p, const Vec3& lo, const Vec3& hi) {
  return p[0] >= lo.x() && p[0] <= hi.x() && p[1] >= lo.y() && p[1] <= hi.y() && p[2] >= lo.z() && p[2] <= hi.z();
}

// What the drift checks: the domain, and (moved2 ≥ 0) how far a sphere may move from where
// the list was built before the list is rebuilt: the square of half the skin, or with
// per-sphere skins (half_skin not null) the square of the sphere's own half skin.
struct DriftLimits {
  Vec3 lo, hi;
  double moved2;
  const double* half_skin = nullptr;
  // the square of the distance sphere i may move
  double moved2_of(std::int64_t i) const { return half_skin ? half_skin[i] * half_skin[i] : moved2; }
};
struct DriftNotes {
  bool moved_far = false, leaving = false;
  DriftNotes& operator|=(const DriftNotes& o) {
    moved_far = moved_far || o.moved_far, leaving = leaving || o.leaving;
    return *this;
  }
};

// A body's spheres placed from its position and rotation matrix r; notes whether one moved
// beyond the list's reach (check_moves) and whether the body left the domain.
[[gnu::always_inline]] inline DriftNotes place_spheres(const Model& model, State& s, std::int64_t b, const Eigen::Matrix3d& r,
                                                       const DriftLimits& lim, bool check_moves) {
  const Shape& sh = model.shapes[s.body_shape[b]];
  const std::int32_t first = s.first_sphere[b], last = s.first_sphere[b + 1];
  DriftNotes notes;
  for (std::int32_t i = first; i < last; ++i) s.sphere_position[i] = s.position[b] + r * sh.offsets[s.sphere_index[i]];
  if (check_moves && lim.moved2 >= 0)
    for (std::int32_t i = first; i < last; ++i)
      if ((s.sphere_position[i] - s.neighbours.position_at_build[i]).squaredNorm() > lim.moved2_of(i)) notes.moved_far = true;
  notes.leaving = !inside(s.position[b].data(), lim.lo, lim.hi);
  return notes;
}

// The drift of the bodies of [begin, end) that are not balls: the half kick, the move, the
// rotation (exact for equal moments; otherwise free_rotor, in blocks of SIMD lanes,
// clump_rotation.hpp), and their spheres placed.
DriftNotes drift_clumps(const Model& model, State& s, std::int64_t begin, std::int64_t end, const DriftLimits& lim) {
  const double dt = model.time_step, half = dt / 2;
  DriftNotes notes;
  ClumpRotationBlock block;  // (on the stack: 7.7 KB)
  block.n = 0;
  auto rotate_block = [&] {
    rotate_clump_block(block, dt);
    for (int k = 0; k < block.n; ++k) {
      const std::int64_t b = block.body[k];
      const Shape& sh = model.shapes[s.body_shape[b]];
      Vec3 body_l;
      if (block.beyond[k] != 0) {
        body_l = free_rotor(sh.inv_inertia, s.angular_momentum[b], s.orientation[b], dt);
      } else {
        s.orientation[b] = Quat(block.qw[k], block.qx[k], block.qy[k], block.qz[k]);
        body_l = Vec3(block.px[k], block.py[k], block.pz[k]);
      }
      const Eigen::Matrix3d r = s.orientation[b].toRotationMatrix();
      s.angular_velocity[b] = r * body_l.cwiseProduct(sh.inv_inertia);
      notes |= place_spheres(model, s, b, r, lim, !notes.moved_far);
    }
    block.n = 0;
  };
  for (std::int64_t b = begin; b < end; ++b) {
    if (!s.alive[b]) continue;
    const Shape& sh = model.shapes[s.body_shape[b]];
    if (sh.ball) continue;
    s.velocity[b] += (s.force[b] * sh.inv_mass + model.gravity) * half;
    s.angular_momentum[b] += s.torque[b] * half;
    s.position[b] += s.velocity[b] * dt;
    if (sh.isotropic) {
      // ω is constant during the drift of a body with equal moments: one exact rotation
      const Vec3 w = s.angular_momentum[b] * sh.inv_inertia.x();
      s.orientation[b] = unit(rotation_by(w * dt) * s.orientation[b]);
      s.angular_velocity[b] = w;
      notes |= place_spheres(model, s, b, s.orientation[b].toRotationMatrix(), lim, !notes.moved_far);
      continue;
    }
    const int k = block.n++;
    const Quat& q = s.orientation[b];
    const Vec3& l = s.angular_momentum[b];
    block.body[k] = b;
    block.ix[k] = sh.inv_inertia.x(), block.iy[k] = sh.inv_inertia.y(), block.iz[k] = sh.inv_inertia.z();
    block.lx[k] = l.x(), block.ly[k] = l.y(), block.lz[k] = l.z();
    block.qw[k] = q.w(), block.qx[k] = q.x(), block.qy[k] = q.y(), block.qz[k] = q.z();
    if (block.n == ClumpRotationBlock::kSize) rotate_block();
  }
  rotate_block();
  return notes;
}

bool has_balls(const Model& model) {
  return std::any_of(model.shapes.begin(), model.shapes.end(), [](const Shape& sh) { return sh.ball; });
}

bool only_balls(const Model& model) {
  return std::all_of(model.shapes.begin(), model.shapes.end(), [](const Shape& sh) { return sh.ball; });
}

// Whether the bodies [b0, b1) of a model of balls only are all in the domain and numbered as
// their spheres (so that a body's columns and its sphere's are the same doubles).
bool simple_ball_run(const State& s, std::int64_t b0, std::int64_t b1) {
  return s.first_sphere[std::size_t(b0)] == b0 && s.first_sphere[std::size_t(b1)] == b1 &&
         std::memchr(s.alive.data() + b0, 0, std::size_t(b1 - b0)) == nullptr;
}

void fill_gravity(BallRun& run, const double* g) {
  for (int b = 0; b < BallRun::kBalls; ++b) run.gravity[3 * b] = g[0], run.gravity[3 * b + 1] = g[1], run.gravity[3 * b + 2] = g[2];
}

// The run's factors per double for the balls [b0, b1): the shape's 1 / m and the inverse
// moment, and (mass not null) the body's mass. A run of one shape (and mass) finds them
// already there when the run before it was of the same (a one-species bed: every run).
void fill_factors(BallRun& run, const Shape* shapes, const int* body_shape, const double* mass, std::int64_t b0,
                  std::int64_t b1) {
  run.n = 3 * std::size_t(b1 - b0);
  const int shape = body_shape[b0];
  const double m = mass ? mass[b0] : 0.0;
  bool uniform = true;
  for (std::int64_t b = b0; b < b1; ++b) uniform &= body_shape[b] == shape && (!mass || mass[b] == m);
  if (uniform && run.uniform_shape == shape && run.uniform_mass == m && run.filled >= run.n) return;
  for (std::int64_t b = b0; b < b1; ++b) {
    const Shape& sh = shapes[body_shape[b]];
    const std::size_t o = 3 * std::size_t(b - b0);
    const double inv_m = sh.inv_mass, inv_i = sh.inv_inertia.x();
    for (int k = 0; k < 3; ++k) {
      run.inv_mass[o + k] = inv_m, run.inv_inertia[o + k] = inv_i;
      if (mass) run.mass[o + k] = mass[b];
    }
  }
  run.uniform_shape = uniform ? shape : -1;
  run.uniform_mass = m;
  run.filled = run.n;
}

// The first half kick and the drift of the live bodies [begin, end): the balls here (in a
// model of balls only, runs of them in SIMD lanes, ball_drift.hpp), the others in
// drift_clumps; the balls' rotations a block at a time.
DriftNotes drift_share(const Model& model, State& s, std::int64_t begin, std::int64_t end, const DriftLimits& lim) {
  const double dt = model.time_step, half = dt / 2;
  const BallColumns c(s);
  const char* const alive = s.alive.data();
  const int* const body_shape = s.body_shape.data();
  const Shape* const shapes = model.shapes.data();
  const double g[3] = {model.gravity.x(), model.gravity.y(), model.gravity.z()};
  const Vec3 lo = lim.lo, hi = lim.hi;  // (copies: the double stores below may alias lim's)
  const double moved2 = lim.moved2;
  const double* const half_skin = lim.half_skin;
  if (!has_balls(model)) return drift_clumps(model, s, begin, end, lim);
  DriftNotes notes;
  bool balls = false, others = false;
  // (accumulated without a branch: a store to notes and a test of it on every ball kept each
  // iteration waiting for the last one's comparison)
  bool moved_far = false, leaving = false;
  // the balls of [b0, b1) one at a time (the others noted for drift_clumps)
  auto balls_one_by_one = [&](std::int64_t b0, std::int64_t b1) {
    for (std::int64_t b = b0; b < b1; ++b) {
      if (!alive[b]) continue;
      const Shape& sh = shapes[body_shape[b]];
      if (!sh.ball) {
        others = true;
        continue;
      }
      balls = true;
      // the general path's arithmetic, component by component
      const double inv_m = sh.inv_mass, inv_i = sh.inv_inertia.x();
      const std::int32_t sphere = c.first_sphere[b];
      const std::size_t o = 3 * std::size_t(b), os = 3 * std::size_t(sphere);
      double x[3];
      for (int k = 0; k < 3; ++k) {
        const double v = c.velocity[o + k] + (c.force[o + k] * inv_m + g[k]) * half;
        const double l = c.momentum[o + k] + c.torque[o + k] * half;
        x[k] = c.position[o + k] + v * dt;
        c.velocity[o + k] = v;
        c.position[o + k] = x[k];
        c.momentum[o + k] = l;
        c.omega[o + k] = l * inv_i;
        c.sphere_position[os + k] = x[k];
      }
      // the list's reach and the domain
      if (moved2 >= 0) {
        const double dx = x[0] - c.at_build[os], dy = x[1] - c.at_build[os + 1], dz = x[2] - c.at_build[os + 2];
        const double h = half_skin ? half_skin[sphere] : 0;
        moved_far |= (dx * dx + dy * dy) + dz * dz > (half_skin ? h * h : moved2);
      }
      leaving |= !inside(x, lo, hi);
    }
  };
  // the balls' rotations of [b0, b1), a block at a time in SIMD lanes (ball_rotation.hpp); a
  // lane beyond the series' range is left to rotate_ball
  // (live_balls: every body of [b0, b1) is a live ball, nothing to test)
  auto rotate_blocks = [&](std::int64_t b0, std::int64_t b1, bool live_balls) {
    BallRotationBlock block;  // (on the stack: 4.6 KB)
    auto rotate_block = [&] {
      rotate_ball_block(block);
      for (int k = 0; k < block.n; ++k) {
        const std::int64_t b = block.body[k];
        if (block.beyond[k] != 0) {
          rotate_ball(c, b, dt);
          continue;
        }
        double* const q = c.orientation + 4 * std::size_t(b);  // x, y, z, w
        q[0] = block.qx[k], q[1] = block.qy[k], q[2] = block.qz[k], q[3] = block.qw[k];
      }
      block.n = 0;
    };
    block.n = 0;
    for (std::int64_t b = b0; b < b1; ++b) {
      if (!live_balls && (!alive[b] || !shapes[body_shape[b]].ball)) continue;
      const int k = block.n++;
      const std::size_t o = 3 * std::size_t(b);
      const double* const q = c.orientation + 4 * std::size_t(b);
      block.body[k] = b;
      block.vx[k] = c.omega[o] * dt, block.vy[k] = c.omega[o + 1] * dt, block.vz[k] = c.omega[o + 2] * dt;
      block.qx[k] = q[0], block.qy[k] = q[1], block.qz[k] = q[2], block.qw[k] = q[3];
      if (block.n == BallRotationBlock::kSize) rotate_block();
    }
    rotate_block();
  };
  if (only_balls(model)) {
    // runs of live balls numbered as their spheres in SIMD lanes (ball_drift.hpp), the same
    // arithmetic; a run with a body not (yet, or any more) in the domain one by one
    BallRun run;
    fill_gravity(run, g);
    // the checks of the run from ball b0
    auto checks_from = [&](std::int64_t b0) {
      BallChecks k;
      if (moved2 >= 0) k.at_build = c.at_build + 3 * std::size_t(b0), k.half_skin = half_skin ? half_skin + b0 : nullptr;
      k.moved2 = moved2;
      for (int d = 0; d < 3; ++d) k.lo[d] = lo[d], k.hi[d] = hi[d];
      return k;
    };
    for (std::int64_t b0 = begin; b0 < end; b0 += BallRun::kBalls) {
      const std::int64_t b1 = std::min(end, b0 + BallRun::kBalls);
      if (!simple_ball_run(s, b0, b1)) {
        balls_one_by_one(b0, b1);
        rotate_blocks(b0, b1, false);
        continue;
      }
      fill_factors(run, shapes, body_shape, nullptr, b0, b1);
      const std::size_t o = 3 * std::size_t(b0);
      drift_ball_run(run, {c.force + o, c.torque + o, c.velocity + o, c.position + o, c.momentum + o, c.omega + o, c.sphere_position + o},
                     dt, half);
      const BallCheckNotes n = check_ball_run(std::size_t(b1 - b0), c.position + o, checks_from(b0));
      moved_far |= n.moved_far, leaving |= n.leaving;
      rotate_blocks(b0, b1, true);
    }
  } else {
    balls_one_by_one(begin, end);
    if (balls) rotate_blocks(begin, end, false);
  }
  notes.moved_far = moved_far, notes.leaving = leaving;
  if (others) notes |= drift_clumps(model, s, begin, end, lim);
  return notes;
}

// Body b that is not a ball: its spheres' forces summed, the torque about the centre of
// mass, then (kick > 0, alive) the kick; out of line in finish_body for the loops that also
// sum balls (which then keep their pointers in registers).
[[gnu::always_inline]] inline void finish_body_here(const Model& model, State& s, std::int64_t b, double kick) {
  Vec3 f = Vec3::Zero(), t = Vec3::Zero();
  for (std::int32_t i = s.first_sphere[b]; i < s.first_sphere[b + 1]; ++i) {
    f += s.sphere_force[i];
    t += (s.sphere_position[i] - s.position[b]).cross(s.sphere_force[i]) + s.sphere_torque[i];
  }
  s.force[b] = f;
  s.torque[b] = t;
  if (kick > 0 && s.alive[b]) {
    s.velocity[b] += (f / s.body_mass[b] + model.gravity) * kick;
    s.angular_momentum[b] += t * kick;
    s.angular_velocity[b] = angular_velocity_of(model, s, b);
  }
}

[[gnu::noinline]] void finish_body(const Model& model, State& s, std::int64_t b, double kick) {
  finish_body_here(model, s, b, kick);
}

// Bodies [begin, end): the sums of their spheres' forces and the second half kick. A ball's
// sums are its sphere's (no lever arm), kicked here on doubles through local pointers (as
// drift_share, and with the general path's arithmetic); other bodies in finish_body.
void finish_bodies(const Model& model, State& s, std::int64_t begin, std::int64_t end, double kick) {
  const double *const sf = s.sphere_force.data()->data(), *const st = s.sphere_torque.data()->data();
  double *const force = s.force.data()->data(), *const torque = s.torque.data()->data();
  double *const velocity = s.velocity.data()->data(), *const momentum = s.angular_momentum.data()->data();
  double* const omega = s.angular_velocity.data()->data();
  const double* const mass = s.body_mass.data();
  const std::int32_t* const first = s.first_sphere.data();
  const char* const alive = s.alive.data();
  const int* const body_shape = s.body_shape.data();
  const Shape* const shapes = model.shapes.data();
  const double g[3] = {model.gravity.x(), model.gravity.y(), model.gravity.z()};
  if (!has_balls(model)) {
    for (std::int64_t b = begin; b < end; ++b) finish_body_here(model, s, b, kick);
    return;
  }
  // a ball's sums and kick, the general path's arithmetic component by component
  auto balls_one_by_one = [&](std::int64_t b0, std::int64_t b1) {
    for (std::int64_t b = b0; b < b1; ++b) {
      const Shape& sh = shapes[body_shape[b]];
      if (!sh.ball) {
        finish_body(model, s, b, kick);
        continue;
      }
      const std::size_t o = 3 * std::size_t(b), os = 3 * std::size_t(first[b]);
      const bool kicked = kick > 0 && alive[b];
      const double m = mass[b], inv_i = sh.inv_inertia.x();
      for (int k = 0; k < 3; ++k) {
        const double f = sf[os + k], t = st[os + k];
        force[o + k] = f;
        torque[o + k] = t;
        if (!kicked) continue;
        velocity[o + k] += (f / m + g[k]) * kick;
        const double l = momentum[o + k] + t * kick;
        momentum[o + k] = l;
        omega[o + k] = l * inv_i;
      }
    }
  };
  if (!only_balls(model)) return balls_one_by_one(begin, end);
  // runs in SIMD lanes (ball_drift.hpp), as in drift_share
  BallRun run;
  fill_gravity(run, g);
  for (std::int64_t b0 = begin; b0 < end; b0 += BallRun::kBalls) {
    const std::int64_t b1 = std::min(end, b0 + BallRun::kBalls);
    if (!simple_ball_run(s, b0, b1)) {
      balls_one_by_one(b0, b1);
      continue;
    }
    fill_factors(run, shapes, body_shape, mass, b0, b1);
    const std::size_t o = 3 * std::size_t(b0);
    kick_ball_run(run, {sf + o, st + o, force + o, torque + o, velocity + o, momentum + o, omega + o}, kick);
  }
}


// Runs f on each share thread `me` of a team of `got` owns: share t on thread t, or in turn
// if the team has fewer threads than shares (a call from inside another team call).
template <class F>
void for_my_shares(const State& s, int me, int got, int nt, F&& f) {
  for (int t = me; t < nt; t += got) f(share_of(s, t, nt));
}

// Adds the seconds this thread works on its share's forces, between resume() and pause(),
// to the share's account (neighbours.hpp, ensure_shares); only when each thread has one
// share. The drift is not timed: the drift and the forces are each followed by a barrier,
// so each must be balanced on its own, and balancing their sum left the forces 2-9 µs a
// step apart on the bench pour (the share with the boundary was slower in the forces, the
// other, with more bodies, in the drift).
class ShareClock {
 public:
  ShareClock(State& s, int me, int got, int nt) : s_(s), me_(me), on_(nt > 1 && got == nt), running_(on_) {
    if (on_) start_ = omp_get_wtime();
  }
  void pause() {
    if (running_) busy_ += omp_get_wtime() - start_, running_ = false;
  }
  void resume() {
    if (on_) start_ = omp_get_wtime(), running_ = true;
  }
  ~ShareClock() {
    pause();
    if (on_) s_.neighbours.share_seconds[std::size_t(me_)] += busy_;
  }

 private:
  State& s_;
  int me_;
  bool on_, running_;
  double start_ = 0, busy_ = 0;
};

}  // namespace

namespace {

// How many spheres ahead of the pair loop their histories are fetched into the cache, and
// from what size of the history on (a bench deck's fits in the cache, and its pair loop ran
// ~2 % slower with the hints).
constexpr std::int64_t kPrefetchAhead = 4;
constexpr std::size_t kPrefetchFromBytes = std::size_t(2) << 20;

// Asks for the cache lines of [first, last) to be loaded (a hint: no effect on results).
inline void prefetch_range(const Vec3* first, const Vec3* last) {
  const char* const end = reinterpret_cast<const char*>(last);
  for (const char* p = reinterpret_cast<const char*>(first); p < end; p += 64) __builtin_prefetch(p, 1);
  __builtin_prefetch(end - 1, 1);
}

// Forces of the current positions; with kick > 0 the bodies' velocities and momenta are
// then advanced by kick seconds in the same pass (the second half kick of a step).
StepDiagnostics forces(const Model& model, State& s, double kick, bool rebuild) {
  auto& nl = s.neighbours;
  if (rebuild) rebuild_neighbours(model, s);
  const double dt = model.time_step;
  const std::size_t n_walls = model.planes.size() + model.rects.size();
  double worst = 0;
  std::int64_t worst_sphere = -1;
  int contacts = 0;

  const int nt = threads_for(s.n_spheres());
  ensure_shares(s, nt);
  if (nl.batches.size() < std::size_t(nt)) nl.batches.resize(std::size_t(nt));
  nl.share_crossed.resize(std::size_t(nt), -1);
  const std::int64_t evaluation = ++nl.evaluations;
  // what the batches need copied per lane: the law only if there are several, the spheres'
  // offsets from their bodies' centres only if some body is not a single centred sphere
  // (columns not copied hold the one law's index, 0, and zero offsets)
  const bool one_law = model.pair_laws.size() == 1;
  const bool levers = std::any_of(model.shapes.begin(), model.shapes.end(), [](const Shape& sh) { return !sh.ball; });
  const bool prefetch_history = nl.history.tangential.size() * sizeof(Vec3) >= kPrefetchFromBytes;
  if (prefetch_history && nl.touching_end.size() != s.n_spheres()) note_touching_ends(nl);
  // One parallel region, each thread on its own share throughout (neighbours.hpp): the
  // sphere pairs (each pair once, spheres taken backwards), then per sphere the gather of
  // its pairs in a fixed order and its walls, then per body the sum and the kick. The
  // interior of a share needs only this thread's pairs; its boundary waits (a flag per
  // share, no barrier) until the earlier shares have done their pairs with it, which they do
  // first.
  // each thread's worst overlap and contact count, merged below
  struct Tally {
    double worst = 0;
    std::int64_t sphere = -1;
    int contacts = 0;
  };
  // (kept from step to step: no allocation; a reference, so that the team's threads write
  // this thread's vector, not their own thread_local one)
  thread_local std::vector<Tally> kept_tallies;
  std::vector<Tally>& tallies = kept_tallies;
  tallies.assign(std::size_t(nt), Tally{});
  Team::shared().run(nt, [&](const int me, const int got) {
    double my_worst = 0;
    std::int64_t my_sphere = -1;
    int my_contacts = 0;
    // overlap / radius beyond the worst so far (NaN counts as the worst of all); the first
    // test multiplies, with a margin, so that the common case divides nothing (the test that
    // may_hold_worse_overlap makes of a whole batch, contact_batch.hpp: keep the two alike)
    auto note_overlap = [&](double overlap, double radius, std::int64_t i) {
      if (overlap < my_worst * radius * (1 - 1e-9)) return;
      const double ratio = std::isnan(overlap) ? 1e9 : overlap / radius;
      if (ratio > my_worst || (ratio == my_worst && ratio > 0 && i < my_sphere)) my_worst = ratio, my_sphere = i;
    };
    // (the loops below take the arrays they need into locals of their own: Eigen's stores
    // may alias any memory, captured pointers included, which would be loaded again)
    const char* const boundary = nl.boundary.data();
    const std::size_t n_materials = model.materials.size();
    // each sphere's triangles within reach at the last build (null: no mesh, or none listed)
    const std::int32_t* const mesh_start =
        !model.mesh_triangles.empty() && nl.mesh_start.size() == s.n_spheres() + 1 ? nl.mesh_start.data() : nullptr;
    ContactBatch& batch = nl.batches[std::size_t(me)];
    batch.n = 0;
    batch.laws.resize(model.pair_laws.size());
    for (std::size_t l = 0; l < model.pair_laws.size(); ++l) batch.laws[l] = model.pair_laws[l].lane;
    // the rolling spring is copied in and out where the history keeps its column
    batch.epsd = keeps_rolling_history(model.pair_laws);
    if (one_law) std::fill(std::begin(batch.law), std::end(batch.law), 0);
    if (!levers)
      for (double* c : {batch.lix, batch.liy, batch.liz, batch.ljx, batch.ljy, batch.ljz}) std::fill(c, c + ContactBatch::kSize, 0.0);
    // the batch takes pairs or walls (one kind at a time; flushed in between)
    auto lanes_for = [&](bool walls) { std::fill(std::begin(batch.wall), std::end(batch.wall), walls ? 1.0 : 0.0); };
    // the batch's law, then its results added in batch order: sphere i's from zero (pairs)
    // or onto its sum (walls), an interior partner's straight onto its own sums (its row,
    // later in the share, was summed in an earlier lane or flush), a boundary partner's to the
    // pair's slots for its gather
    auto flush = [&] {
      ContactBatch& b = batch;
      evaluate_contacts(b, dt);
      // locals again (Eigen's stores may alias any memory); sphere i's sums are carried in
      // registers over its run of lanes, in the same order as adding lane by lane
      Vec3 *const pair_tangential = nl.history.tangential.data(), *const pair_rolling = nl.history.rolling.data();
      Vec3 *const wall_tangential = nl.wall_history.tangential.data(), *const wall_rolling = nl.wall_history.rolling.data();
      Vec3 *const sf = s.sphere_force.data(), *const st = s.sphere_torque.data();
      Vec3 *const slot_f = nl.force.data(), *const slot_t = nl.torque_j.data();
      const char* const on_boundary = nl.boundary.data();
      const int n = b.n;
      const bool epsd = b.epsd;
      // the worst overlap, lane by lane in lane order, where some lane may beat it (in a bed
      // whose worst is known, few batches have one)
      if (may_hold_worse_overlap(b, my_worst))
        for (int k = 0; k < n; ++k) note_overlap(b.overlap[k], std::min(b.ri[k], b.rj[k]), b.sphere_i[k]);
      std::int32_t current = -1;
      Vec3 f_sum = Vec3::Zero(), t_sum = Vec3::Zero();
      for (int k = 0; k < n; ++k) {
        const std::int32_t p = b.pair[k], i = b.sphere_i[k], j = b.sphere_j[k];
        const Vec3 f(b.fx[k], b.fy[k], b.fz[k]);
        const std::size_t c = p >= 0 ? std::size_t(p) : std::size_t(-1 - p);
        (p >= 0 ? pair_tangential : wall_tangential)[c] = Vec3(b.tx[k], b.ty[k], b.tz[k]);
        if (epsd) (p >= 0 ? pair_rolling : wall_rolling)[c] = Vec3(b.rx[k], b.ry[k], b.rz[k]);
        if (i != current) {
          if (current >= 0) sf[current] = f_sum, st[current] = t_sum;
          current = i, f_sum = sf[i], t_sum = st[i];
        }
        f_sum += f;
        t_sum += Vec3(b.tix[k], b.tiy[k], b.tiz[k]);
        if (j < 0) continue;  // a wall
        const Vec3 t_j(b.tjx[k], b.tjy[k], b.tjz[k]);
        if (on_boundary[j]) {
          slot_f[p] = f;
          slot_t[p] = t_j;
        } else {
          sf[j] -= f;
          st[j] += t_j;
        }
      }
      if (current >= 0) sf[current] = f_sum, st[current] = t_sum;
      b.n = 0;
    };
    // a new lane in the batch (flushed first when full) and the history it starts from,
    // contact c of the columns (b is the thread's batch, and the columns' data the caller's
    // locals, passed in so that nothing is loaded again after a store)
    auto next_lane = [&](ContactBatch& b, const Vec3* tangential, const Vec3* rolling, std::size_t c) {
      if (b.n == ContactBatch::kSize) flush();
      const int k = b.n++;
      const Vec3& t = tangential[c];
      b.tx[k] = t.x(), b.ty[k] = t.y(), b.tz[k] = t.z();
      if (b.epsd) {
        const Vec3& r = rolling[c];
        b.rx[k] = r.x(), b.ry[k] = r.y(), b.rz[k] = r.z();
      }
      return k;
    };
    // sphere i's listed pairs: those touching go to the batch with what the law needs
    auto pairs_of = [&](std::int64_t i) {
      // the arrays in locals: the char store to touching below may alias any memory, the
      // captured pointers included, which would then be loaded again for every pair
      const Vec3* const pos = s.sphere_position.data();
      const double* const radius = s.sphere_radius.data();
      const std::int32_t* const body = s.sphere_body.data();
      const int* const material = s.sphere_material.data();
      const Vec3 *const x = s.position.data(), *const v = s.velocity.data(), *const w = s.angular_velocity.data();
      const double *const mass = s.body_mass.data(), *const inertia = s.body_inertia_min.data();
      const std::int32_t *const start = nl.start.data(), *const partner = nl.partner.data();
      const std::int32_t* const touching_end = nl.touching_end.data();
      char* const touching = nl.touching.data();
      Vec3 *const tangential = nl.history.tangential.data(), *const rolling = nl.history.rolling.data();
      const bool has_rolling = !nl.history.rolling.empty();
      const bool copy_law = !one_law, copy_levers = levers;
      // the pair history of the sphere kPrefetchAhead on in this loop (which runs backwards):
      // a heap's history columns are far larger than the cache, and a touching pair's load of
      // its history, the only scattered read here, waited for memory (half of a clump heap's
      // pair loop in perf); of its pairs touching at the build only, as a pair apart has a
      // zero history until it touches (a clumped heap's rows are mostly pairs apart, and
      // hinting every pair's took a tenth of its pair loop)
      if (prefetch_history && i >= kPrefetchAhead) {
        const std::int32_t a = start[i - kPrefetchAhead], e = touching_end[i - kPrefetchAhead];
        if (e > a) {
          prefetch_range(tangential + a, tangential + e);
          if (has_rolling) prefetch_range(rolling + a, rolling + e);
        }
      }
      int contacts = 0;
      ContactBatch& b = batch;
      const std::int32_t bi = body[i];
      const Vec3 pos_i = pos[i], x_bi = x[bi], v_bi = v[bi], w_bi = w[bi];
      const Vec3 lever_i = pos_i - x_bi;  // sphere centre from its body's centre (0 for a sphere)
      const double pix = pos_i.x(), piy = pos_i.y(), piz = pos_i.z();
      const double ri = radius[i], mi = mass[bi], ii = inertia[bi];
      const std::int32_t law_i = material[i] * std::int32_t(n_materials);
      s.sphere_force[i].setZero();
      s.sphere_torque[i].setZero();
      for (std::int32_t p = start[i], end = start[i + 1]; p < end; ++p) {
        const std::int32_t j = partner[p];
        // per component on doubles: an Eigen temporary here goes through the stack
        const double* const pj = pos[j].data();
        const double dx = pix - pj[0], dy = piy - pj[1], dz = piz - pj[2];
        const double rj = radius[j];
        const double reach = ri + rj, d2 = dx * dx + dy * dy + dz * dz;
        // (the list holds live spheres only: a death rebuilds it before the forces)
        if (d2 >= reach * reach) {
          // not touching: only a contact that just ended needs its memory cleared
          if (touching[p]) {
            touching[p] = 0;
            tangential[p].setZero();
            if (has_rolling) rolling[p].setZero();
          }
          continue;
        }
        ++contacts;
        touching[p] = 1;
        const int k = next_lane(b, tangential, rolling, std::size_t(p));
        b.pair[k] = p, b.sphere_i[k] = std::int32_t(i), b.sphere_j[k] = j;
        if (copy_law) b.law[k] = law_i + material[j];
        const std::int32_t bj = body[j];
        b.dx[k] = dx, b.dy[k] = dy, b.dz[k] = dz;
        b.ri[k] = ri, b.rj[k] = rj, b.mi[k] = mi, b.mj[k] = mass[bj];
        b.ii[k] = ii, b.ij[k] = inertia[bj];
        const Vec3 dv = v_bi - v[bj], w_bj = w[bj];
        b.dvx[k] = dv.x(), b.dvy[k] = dv.y(), b.dvz[k] = dv.z();
        b.wix[k] = w_bi.x(), b.wiy[k] = w_bi.y(), b.wiz[k] = w_bi.z();
        b.wjx[k] = w_bj.x(), b.wjy[k] = w_bj.y(), b.wjz[k] = w_bj.z();
        if (copy_levers) {
          const Vec3 lever_j = pos[j] - x[bj];
          b.lix[k] = lever_i.x(), b.liy[k] = lever_i.y(), b.liz[k] = lever_i.z();
          b.ljx[k] = lever_j.x(), b.ljy[k] = lever_j.y(), b.ljz[k] = lever_j.z();
        }
      }
      my_contacts += contacts;
    };
    // the pairs in which sphere i is the partner, in a fixed order, and its walls
    // (a boundary sphere takes its slots off its own sums in reverse pair order, as the
    // backward pair loop takes an interior sphere's: the same operations, so the result is the
    // same for any split)
    auto gather_and_walls = [&](std::int64_t i) {
      // (the arrays in locals, as in pairs_of: every Eigen store below may alias any memory)
      const std::int32_t b = s.sphere_body[i];
      const bool alive = s.alive[b] != 0;
      // (an interior sphere's sums are complete already; most spheres have no triangle in reach)
      const bool slots = boundary[i] != 0, mesh = alive && mesh_start && mesh_start[i] != mesh_start[i + 1];
      if (slots || mesh) {
        Vec3 *const sphere_force = s.sphere_force.data(), *const sphere_torque = s.sphere_torque.data();
        Vec3 f = sphere_force[i], t = sphere_torque[i];
        if (slots) {
          const std::int32_t *const gather_start = nl.gather_start.data(), *const gather = nl.gather.data();
          const char* const touching = nl.touching.data();
          const Vec3 *const slot_force = nl.force.data(), *const slot_torque = nl.torque_j.data();
          for (std::int32_t g = gather_start[i + 1] - 1; g >= gather_start[i]; --g) {
            const std::int32_t p = gather[g];
            if (!touching[p]) continue;
            f -= slot_force[p];
            t += slot_torque[p];
          }
        }
        if (mesh) add_mesh_contacts(model, s, i, f, t, my_worst, my_sphere, my_contacts);
        sphere_force[i] = f;
        sphere_torque[i] = t;
      }
      // the walls touching it go to the batch, whose flush adds them in wall order
      if (!alive || !n_walls) return;
      const double r = s.sphere_radius[i];
      auto wall = [&](std::size_t w) __attribute__((always_inline)) {
        const std::size_t slot = std::size_t(i) * n_walls + w;
        Vec3 normal;
        double overlap;
        int material;
        if (w < model.planes.size()) {
          const PlaneWall& pw = model.planes[w];
          overlap = r - (s.sphere_position[i] - pw.point).dot(pw.normal);
          normal = pw.normal;
          material = pw.material;
        } else {
          const RectWall& rw = model.rects[w - model.planes.size()];
          const Vec3& p = s.sphere_position[i];
          // the rectangle is at least as far as its plane: most listed spheres end here,
          // with no square root
          if (std::abs((p - rw.centre).dot(rw.normal)) >= r) {
            nl.wall_history.clear(slot);
            return;
          }
          const RectGap gap = gap_to(rw, p);
          overlap = r - gap.distance;
          normal = gap.direction;
          material = rw.material;
        }
        if (overlap <= 0) {
          nl.wall_history.clear(slot);
          return;
        }
        ++my_contacts;
        const int k = next_lane(batch, nl.wall_history.tangential.data(), nl.wall_history.rolling.data(), slot);
        batch.pair[k] = -1 - std::int32_t(slot), batch.sphere_i[k] = std::int32_t(i), batch.sphere_j[k] = -1;
        if (!one_law) batch.law[k] = std::int32_t(s.sphere_material[i] * n_materials + material);
        batch.wall_overlap[k] = overlap;
        batch.dx[k] = normal.x(), batch.dy[k] = normal.y(), batch.dz[k] = normal.z();
        const double m = s.body_mass[b], inertia_b = s.body_inertia_min[b];
        batch.ri[k] = batch.rj[k] = r, batch.mi[k] = batch.mj[k] = m, batch.ii[k] = batch.ij[k] = inertia_b;
        const Vec3& v_b = s.velocity[b];
        const Vec3& w_b = s.angular_velocity[b];
        batch.dvx[k] = v_b.x(), batch.dvy[k] = v_b.y(), batch.dvz[k] = v_b.z();
        batch.wix[k] = w_b.x(), batch.wiy[k] = w_b.y(), batch.wiz[k] = w_b.z();
        if (levers) {
          const Vec3 lever = s.sphere_position[i] - s.position[b];
          batch.lix[k] = lever.x(), batch.liy[k] = lever.y(), batch.liz[k] = lever.z();
        }
      };
      // the walls within reach at the last build (bit w of the mask; bit 63 stands for wall
      // 63 and all beyond, which are always visited), in wall order
      for (std::uint64_t m = nl.wall_mask[i]; m; m &= m - 1) wall(std::size_t(__builtin_ctzll(m)));
      for (std::size_t w = 64; w < n_walls; ++w) wall(w);
    };
    // bodies [body_begin, body_end): their spheres' gathers and walls, then their sums and
    // kicks, a run of bodies at a time, so that the sums read what the flush just wrote while
    // it is still in the cache (a share of a large heap is far larger than the cache; each
    // sphere's lanes are added in the same order however the runs fall)
    auto finish = [&](std::int64_t body_begin, std::int64_t body_end) {
      constexpr std::int64_t kRun = 512;
      lanes_for(true);
      for (std::int64_t b0 = body_begin; b0 < body_end; b0 += kRun) {
        const std::int64_t b1 = std::min(body_end, b0 + kRun);
        for (std::int64_t i = s.first_sphere[b0]; i < s.first_sphere[b1]; ++i) gather_and_walls(i);
        flush();
        finish_bodies(model, s, b0, b1, kick);
      }
    };
    ShareClock clock(s, me, got, nt);
    for_my_shares(s, me, got, nt, [&](const WorkShare& w) {
      // backwards, so that the pairs with later shares come first; then say they are done
      lanes_for(false);
      for (std::int64_t i = w.sphere_end - 1; i >= w.cross_sphere; --i) pairs_of(i);
      flush();
      __atomic_store_n(&nl.share_crossed[std::size_t(w.index)], evaluation, __ATOMIC_RELEASE);
      for (std::int64_t i = w.cross_sphere - 1; i >= w.sphere_begin; --i) pairs_of(i);
      flush();
      finish(w.inner_body, w.body_end);
    });
    // a boundary waits for the earlier shares' pairs with it (every thread has finished its
    // own pair loops before it waits, so the wait always ends)
    for_my_shares(s, me, got, nt, [&](const WorkShare& w) {
      if (w.inner_body == w.body_begin) return;
      clock.pause();
      for (int t = 0, k = 0; t < w.index; ++t)
        while (__atomic_load_n(&nl.share_crossed[std::size_t(t)], __ATOMIC_ACQUIRE) != evaluation) Team::relax(k);
      clock.resume();
      finish(w.body_begin, w.inner_body);
    });
    clock.pause();
    tallies[std::size_t(me)] = {my_worst, my_sphere, my_contacts};
  });
  for (const Tally& t : tallies) {
    contacts += t.contacts;
    if (t.worst > worst || (t.worst == worst && t.sphere >= 0 && t.sphere < worst_sphere)) {
      worst = t.worst;
      worst_sphere = t.sphere;
    }
  }

  StepDiagnostics diag;
  diag.max_overlap_ratio = worst;
  diag.worst_body = worst_sphere >= 0 ? s.body_id[s.sphere_body[worst_sphere]] : -1;
  diag.contacts = contacts;
  return diag;
}

}  // namespace

StepDiagnostics compute_forces(const Model& model, State& s) { return forces(model, s, 0.0, needs_rebuild(model, s)); }

StepDiagnostics step(const Model& model, State& s) {
  const double dt = model.time_step, half = dt / 2;
  // new bodies enter at rest relative to their insertion velocity, with no force yet
  if (!s.factories.empty() && !factories_finished(s)) run_factories(model, s);
  const std::int64_t nb = static_cast<std::int64_t>(s.n_bodies());
  auto& nl = s.neighbours;
  const double limit2 = 0.25 * model.skin * model.skin;
  const bool per_sphere = model.per_sphere_skin();
  const bool list_current = list_is_current(model, s);
  bool moved_far = !list_current, leaving = false;
  const int nt = threads_for(s.n_spheres());
  ensure_shares(s, nt);
  // first half kick and drift, each thread on its share; notes whether the list must be
  // rebuilt and who left
  const DriftLimits limits{model.domain_min, model.domain_max, list_current ? limit2 : -1.0,
                           list_current && per_sphere ? nl.half_skin.data() : nullptr};
  thread_local std::vector<DriftNotes> kept_notes;  // (as the forces' tallies)
  std::vector<DriftNotes>& notes = kept_notes;
  notes.assign(std::size_t(nt), DriftNotes{});
  Team::shared().run(nt, [&](const int me, const int got) {
    DriftNotes mine;
    for_my_shares(s, me, got, nt,
                  [&](const WorkShare& share) { mine |= drift_share(model, s, share.body_begin, share.body_end, limits); });
    notes[std::size_t(me)] = mine;
  });
  for (const DriftNotes& n : notes) moved_far = moved_far || n.moved_far, leaving = leaving || n.leaving;
  // bodies that left the domain are removed (and counted); a NaN is an unstable run
  for (std::int64_t b = 0; b < nb && leaving; ++b) {
    if (!s.alive[b]) continue;
    const Vec3& p = s.position[b];
    if (!p.allFinite() || !s.velocity[b].allFinite()) {
      std::ostringstream m;
      m << "body " << s.body_id[b] << " has a non-finite position or velocity at t = " << s.time + dt
        << " s; likely cause: the time step (" << dt << " s) is too large for the contact stiffness";
      throw core::RunError(m.str());
    }
    if (!inside(p.data(), model.domain_min, model.domain_max)) {
      s.alive[b] = 0;
      ++s.bodies_lost;
      s.velocity[b].setZero();
      s.angular_momentum[b].setZero();
      s.angular_velocity[b].setZero();
    }
  }
  // forces, then the second half kick in the same pass; a death forces a rebuild so its
  // pairs leave the list
  const StepDiagnostics diag = forces(model, s, half, moved_far || leaving);
  s.time += dt;
  ++s.steps;
  if (diag.max_overlap_ratio > model.max_overlap) {
    std::ostringstream m;
    m << "body " << diag.worst_body << " overlaps a neighbour or wall by " << 100 * diag.max_overlap_ratio
      << " % of its radius at t = " << s.time << " s; likely cause: bodies inserted overlapping, or a time step ("
      << dt << " s) or impact speed too large for the stiffness";
    throw core::RunError(m.str());
  }
  return diag;
}

}  // namespace dem
