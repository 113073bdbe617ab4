#include "dem/step.hpp"

#include <cmath>
#include <omp.h>
#include <sstream>

#include "core/error.hpp"
#include "dem/contact_law.hpp"
#include "dem/factory.hpp"
#include "dem/mesh_contacts.hpp"
#include "dem/neighbours.hpp"

namespace dem {
namespace {

// Taylor coefficients of cos(θ/2) and sin(θ/2)/θ as multipliers: without -ffast-math a
// division by a constant stays a division, and these sit in the rotor's dependency chain.
constexpr double kInv8 = 1.0 / 8, kInv48 = 1.0 / 48, kInv384 = 1.0 / 384, kInv3840 = 1.0 / 3840;

// cos(θ/2) and sin(θ/2)/θ of an angle given as a2 = θ². Below θ = 0.01 rad (a sphere spinning
// at 5,000 rad/s for 2 µs) the Taylor series to fourth order is exact to double rounding: the
// first term left out, θ⁶/46080, is under 2.2e-17; above it the trigonometric form.
struct HalfAngle {
  double c, k;
};
[[gnu::always_inline]] inline HalfAngle half_angle(double a2) {
  if (a2 < 1e-4) [[likely]]
    return {1 - a2 * kInv8 + a2 * a2 * kInv384, 0.5 - a2 * kInv48 + a2 * a2 * kInv3840};
  const double a = std::sqrt(a2);
  return {std::cos(a / 2), std::sin(a / 2) / a};
}

// The rotation by the rotation vector v (angle |v|).
[[gnu::always_inline]] inline Quat rotation_by(const Vec3& v) {
  const HalfAngle h = half_angle(v.squaredNorm());
  return Quat(h.c, h.k * v.x(), h.k * v.y(), h.k * v.z());
}

// Rotates a body (orientation q, world angular momentum L fixed) freely for dt by the
// symmetric splitting X(h/2) Y(h/2) Z(h) Y(h/2) X(h/2) about its principal axes; returns
// the body-frame angular momentum at the end. Each sub-rotation turns about one body axis,
// so it is written out: a 2-D rotation of the momentum and a sparse quaternion product
// (half the multiplications of the general ones, and no division in the chain).
Vec3 free_rotor(const Vec3& inertia, const Vec3& world_l, Quat& q, double dt) {
  Vec3 pi = q.conjugate() * world_l;  // body-frame momentum
  const Vec3 inv_inertia = inertia.cwiseInverse();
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
  q = Quat(w, x.x(), x.y(), x.z()).normalized();
  return pi;
}

// Closest point of a rectangle wall to p.
Vec3 closest_on_rect(const RectWall& w, const Vec3& p) {
  const Vec3 d = p - w.centre;
  const double a = std::clamp(d.dot(w.u), -w.half_u, w.half_u);
  const double b = std::clamp(d.dot(w.v), -w.half_v, w.half_v);
  return w.centre + a * w.u + b * w.v;
}

// Threads for this step's loops: one below kParallelMin spheres, where forking costs more
// than it saves.
int threads_for(const State& s) { return s.n_spheres() > kParallelMin ? omp_get_max_threads() : 1; }

// Runs f on each share this thread owns: share t on thread t, or in turn if OpenMP gave
// the region fewer threads than asked for.
template <class F>
void for_my_shares(const State& s, int nt, F&& f) {
  const int got = omp_get_num_threads();
  for (int t = omp_get_thread_num(); t < nt; t += got) f(share_of(s, t, nt));
}

// Adds the seconds this thread works on its share, between resume() and pause(), to the
// share's account (neighbours.hpp, ensure_shares); only when each thread has one share.
class ShareClock {
 public:
  ShareClock(State& s, int nt) : s_(s), on_(nt > 1 && omp_get_num_threads() == nt), running_(on_) {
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
    if (on_) s_.neighbours.share_seconds[omp_get_thread_num()] += busy_;
  }

 private:
  State& s_;
  bool on_, running_;
  double start_ = 0, busy_ = 0;
};

}  // namespace

namespace {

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

  const int nt = threads_for(s);
  ensure_shares(s, nt);
  // One parallel region, each thread on its own share throughout (neighbours.hpp): the
  // sphere pairs (each pair once, results kept per pair), then per sphere the gather of its
  // pairs in a fixed order and its walls, then per body the sum and the kick. The interior
  // of a share needs only this thread's pairs; the barrier waits for the other threads'
  // pairs before the boundary bodies are finished.
#pragma omp parallel num_threads(nt) if (nt > 1)
  {
    double my_worst = 0;
    std::int64_t my_sphere = -1;
    int my_contacts = 0;
    // overlap / radius beyond the worst so far (NaN counts as the worst of all); the first
    // test multiplies, with a margin, so that the common case divides nothing
    auto note_overlap = [&](double overlap, double radius, std::int64_t i) {
      if (overlap < my_worst * radius * (1 - 1e-9)) return;
      const double ratio = std::isnan(overlap) ? 1e9 : overlap / radius;
      if (ratio > my_worst || (ratio == my_worst && ratio > 0 && i < my_sphere)) my_worst = ratio, my_sphere = i;
    };
    const char* boundary = nl.boundary.data();
    const double inv_dt = 1 / dt;
    auto pairs_of = [&](std::int64_t i) {
      // sphere i's and its body's values, once (the stores below could alias them)
      const std::int32_t bi = s.sphere_body[i];
      const Vec3 pos_i = s.sphere_position[i], x_bi = s.position[bi], v_bi = s.velocity[bi], w_bi = s.angular_velocity[bi];
      const double ri = s.sphere_radius[i], mi = s.body_mass[bi], ii = s.body_inertia_min[bi];
      const bool alive_i = s.alive[bi];
      const int material_i = s.sphere_material[i];
      Vec3 f_i = Vec3::Zero(), t_i = Vec3::Zero();
      for (std::int32_t p = nl.start[i]; p < nl.start[i + 1]; ++p) {
        const std::int32_t j = nl.partner[p];
        const std::int32_t bj = s.sphere_body[j];
        const Vec3 pos_j = s.sphere_position[j];
        const Vec3 d = pos_i - pos_j;
        const double rj = s.sphere_radius[j];
        const double reach = ri + rj, d2 = d.squaredNorm();
        if (d2 >= reach * reach || !alive_i || !s.alive[bj]) {
          // not touching: only a contact that just ended needs its memory cleared
          if (nl.touching[p]) {
            nl.touching[p] = 0;
            nl.history[p] = ContactHistory{};
          }
          continue;
        }
        const double dist = std::sqrt(d2);
        const double overlap = reach - dist;
        ++my_contacts;
        nl.touching[p] = 1;
        note_overlap(overlap, std::min(ri, rj), i);
        const double mj = s.body_mass[bj];
        const PairLaw& law = model.law(material_i, s.sphere_material[j]);
        ContactInput in;
        in.normal = d * (1 / dist);
        in.overlap = overlap;
        // r* = ri rj / (ri + rj) and m* = mi mj / (mi + mj) from one division
        const double q = 1 / (reach * (mi + mj));
        in.r_star = ri * rj * (mi + mj) * q;
        in.m_star = mi * mj * reach * q;
        const Vec3 contact = pos_i - in.normal * (ri - overlap / 2);
        const Vec3 w_bj = s.angular_velocity[bj];
        in.v_rel = v_bi + w_bi.cross(contact - x_bi) - s.velocity[bj] - w_bj.cross(contact - s.position[bj]);
        in.w_rel = w_bi - w_bj;
        if (law.rolling_model == RollingModel::Cdt) {
          const double ij = s.body_inertia_min[bj];
          in.i_cap = ii * ij / (ii + ij);
        } else if (law.rolling_model == RollingModel::Epsd) {
          const double ij = s.body_inertia_min[bj];
          const double a = ii + mi * ri * ri, b = ij + mj * rj * rj;
          in.i_roll = a * b / (a + b);
        }
        in.dt = dt;
        in.inv_dt = inv_dt;
        const auto out = hertz_mindlin(law, in, nl.history[p]);
        // torques about the spheres' own centres; the body sum adds the lever arms
        f_i += out.force;
        t_i += (contact - pos_i).cross(out.force) + out.rolling_torque;
        const Vec3 torque_j = (contact - pos_j).cross(-out.force) - out.rolling_torque;
        if (boundary[j]) {
          nl.force[p] = out.force;
          nl.torque_j[p] = torque_j;
        } else {
          nl.partner_force[j] -= out.force;
          nl.partner_torque[j] += torque_j;
        }
      }
      s.sphere_force[i] = f_i;
      s.sphere_torque[i] = t_i;
    };
    // the pairs in which sphere i is the partner, in a fixed order, and its walls
    // (a boundary sphere sums its slots from zero in pair order, as the pair loop sums an
    // interior sphere's: the same operations, so the result is the same for any split)
    auto gather_and_walls = [&](std::int64_t i) {
      Vec3 fp = nl.partner_force[i], tp = nl.partner_torque[i];
      if (boundary[i]) {
        for (std::int32_t g = nl.gather_start[i]; g < nl.gather_start[i + 1]; ++g) {
          const std::int32_t p = nl.gather[g];
          if (!nl.touching[p]) continue;
          fp -= nl.force[p];
          tp += nl.torque_j[p];
        }
      } else {
        nl.partner_force[i].setZero();
        nl.partner_torque[i].setZero();
      }
      Vec3 f = s.sphere_force[i] + fp, t = s.sphere_torque[i] + tp;
      const std::int32_t b = s.sphere_body[i];
      if (s.alive[b] && n_walls) {
        const double r = s.sphere_radius[i];
        const std::uint64_t mask = nl.wall_mask[i];
        for (std::size_t w = 0; w < n_walls; ++w) {
          if (w < 64 && !(mask >> w & 1)) continue;  // out of reach until the next build
          ContactHistory& h = nl.wall_history[std::size_t(i) * n_walls + w];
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
            const Vec3 d = s.sphere_position[i] - closest_on_rect(rw, s.sphere_position[i]);
            const double dist = d.norm();
            overlap = r - dist;
            normal = dist > 0 ? Vec3(d / dist) : rw.normal;
            material = rw.material;
          }
          if (overlap <= 0) {
            h = ContactHistory{};
            continue;
          }
          ++my_contacts;
          note_overlap(overlap, r, i);
          add_wall_contact(model, s, i, normal, overlap, material, h, f, t);
        }
      }
      if (s.alive[b] && !model.mesh_triangles.empty()) add_mesh_contacts(model, s, i, f, t, my_worst, my_sphere, my_contacts);
      s.sphere_force[i] = f;
      s.sphere_torque[i] = t;
    };
    // body b: its spheres' forces summed, torque about the centre of mass, then the kick
    auto finish_body = [&](std::int64_t b) {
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
    };
    auto finish = [&](std::int64_t sphere_begin, std::int64_t sphere_end, std::int64_t body_begin, std::int64_t body_end) {
      for (std::int64_t i = sphere_begin; i < sphere_end; ++i) gather_and_walls(i);
      for (std::int64_t b = body_begin; b < body_end; ++b) finish_body(b);
    };
    ShareClock clock(s, nt);
    for_my_shares(s, nt, [&](const WorkShare& w) {
      for (std::int64_t i = w.sphere_begin; i < w.sphere_end; ++i) pairs_of(i);
      finish(w.inner_sphere, w.sphere_end, w.inner_body, w.body_end);
    });
    clock.pause();
#pragma omp barrier
    clock.resume();
    for_my_shares(s, nt, [&](const WorkShare& w) { finish(w.sphere_begin, w.inner_sphere, w.body_begin, w.inner_body); });
    clock.pause();
#pragma omp critical
    {
      contacts += my_contacts;
      if (my_worst > worst || (my_worst == worst && my_sphere >= 0 && my_sphere < worst_sphere)) {
        worst = my_worst;
        worst_sphere = my_sphere;
      }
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
  const bool list_current = nl.position_at_build.size() == s.n_spheres() && nl.start.size() == s.n_spheres() + 1;
  const double limit2 = 0.25 * model.skin * model.skin;
  bool moved_far = !list_current, leaving = false;
  const int nt = threads_for(s);
  ensure_shares(s, nt);
  // first half kick and drift, each thread on its share; notes whether the list must be
  // rebuilt and who left
#pragma omp parallel num_threads(nt) if (nt > 1) reduction(|| : moved_far, leaving)
  {
    ShareClock clock(s, nt);
    for_my_shares(s, nt, [&](const WorkShare& share) {
      for (std::int64_t b = share.body_begin; b < share.body_end; ++b) {
        if (!s.alive[b]) continue;
        const Shape& sh = model.shapes[s.body_shape[b]];
        s.velocity[b] += (s.force[b] / sh.mass + model.gravity) * half;
        s.angular_momentum[b] += s.torque[b] * half;
        s.position[b] += s.velocity[b] * dt;
        if (sh.isotropic) {
          // ω is constant during the drift of a body with equal moments: one exact rotation
          const Vec3 w = s.angular_momentum[b] / sh.inertia.x();
          s.orientation[b] = (rotation_by(w * dt) * s.orientation[b]).normalized();
          s.angular_velocity[b] = w;
        }
        const std::int32_t first = s.first_sphere[b], last = s.first_sphere[b + 1];
        if (sh.isotropic && last - first == 1 && sh.offsets[0].isZero()) {
          s.sphere_position[first] = s.position[b];
        } else {
          Eigen::Matrix3d r;
          if (sh.isotropic) {
            r = s.orientation[b].toRotationMatrix();
          } else {
            const Vec3 body_l = free_rotor(sh.inertia, s.angular_momentum[b], s.orientation[b], dt);
            r = s.orientation[b].toRotationMatrix();
            s.angular_velocity[b] = r * body_l.cwiseQuotient(sh.inertia);
          }
          for (std::int32_t i = first; i < last; ++i) s.sphere_position[i] = s.position[b] + r * sh.offsets[s.sphere_index[i]];
        }
        if (list_current && !moved_far)
          for (std::int32_t i = first; i < last; ++i)
            if ((s.sphere_position[i] - nl.position_at_build[i]).squaredNorm() > limit2) moved_far = true;
        const Vec3& p = s.position[b];
        if (!p.allFinite() || (p.array() < model.domain_min.array()).any() || (p.array() > model.domain_max.array()).any())
          leaving = true;
      }
    });
  }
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
    if ((p.array() < model.domain_min.array()).any() || (p.array() > model.domain_max.array()).any()) {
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
