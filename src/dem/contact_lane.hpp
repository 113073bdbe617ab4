// The Hertz-Mindlin (no slip) force law with rolling friction for ONE contact, written on
// plain doubles and without branches so that a loop over a batch of contacts vectorises
// (contact_batch.cpp, sphere pairs and plane/box walls); mesh contacts call it one at a time
// through contact_law.hpp. No Eigen here: the batch kernel is compiled for several instruction sets
// (target_clones), and Eigen's fixed-size types change their alignment with the target.
//
// Formulas and the two deliberate choices (attractive end of contact allowed, friction limits
// on the ELASTIC normal force) are in contact_law.hpp and ../shared/reference/validation.md.
#pragma once
#include <cmath>

namespace dem {

struct Lane3 {
  double x = 0, y = 0, z = 0;
};
[[gnu::always_inline]] inline double dot(const Lane3& a, const Lane3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
[[gnu::always_inline]] inline Lane3 axpy(double k, const Lane3& a, const Lane3& b) {  // k a + b
  return {k * a.x + b.x, k * a.y + b.y, k * a.z + b.z};
}
[[gnu::always_inline]] inline Lane3 scaled(double k, const Lane3& a) { return {k * a.x, k * a.y, k * a.z}; }
[[gnu::always_inline]] inline Lane3 cross(const Lane3& a, const Lane3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// a where c holds, else b (component by component, so that it stays a select in SIMD lanes)
[[gnu::always_inline]] inline Lane3 pick(bool c, const Lane3& a, const Lane3& b) {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}

// The law's constants for one pair of materials, as the lane reads them.
struct LaneLaw {
  double e_star = 0, g_star = 0;
  double damping = 0;                   // -2 sqrt(5/6) β: S_n's damping is damping · sqrt(S_n m*)
  double tangential_damping_ratio = 0;  // sqrt(S_t / S_n)
  double sliding_friction = 0;
  double rolling_friction = 0;          // 0 when the pair has no rolling resistance
  double rolling_damping = 0;           // epsd only
  double epsd = 0;                      // 1: elastic-plastic spring-dashpot; 0: constant directional torque
};

struct LaneInput {
  Lane3 normal;         // unit, from j towards i
  double overlap = 0;   // > 0
  double r_star = 0, m_star = 0;
  Lane3 v_rel;          // velocity of i's surface minus j's at the contact point
  Lane3 w_rel;          // angular velocity of i minus j
  double i_cap = 0;     // (1/I_i + 1/I_j)^-1: cdt may not reverse the relative spin in a step
  double i_roll = 0;    // effective rolling inertia (Iwashita & Oda): epsd damping
  double dt = 0, inv_dt = 0;
};

struct LaneOutput {
  Lane3 force;           // on i, at the contact point
  Lane3 rolling_torque;  // on i (j receives the opposite)
  double normal_force = 0;
};

// kEpsd: the batch may hold epsd pairs (the rolling spring is then evaluated for every lane
// and kept where law.epsd is 1); without it the rolling history is left alone.
template <bool kEpsd>
[[gnu::always_inline]] inline LaneOutput hertz_mindlin_lane(const LaneLaw& law, const LaneInput& in, Lane3& tangential,
                                                            Lane3& rolling) {
  const Lane3& n = in.normal;
  const double sqrt_rd = std::sqrt(in.r_star * in.overlap);
  const double kn = 2.0 * law.e_star * sqrt_rd;             // S_n
  const double fn_elastic = (2.0 / 3.0) * kn * in.overlap;  // 4/3 E* sqrt(R*) δ^3/2
  const double vn = dot(in.v_rel, n);
  const double cn = law.damping * std::sqrt(kn * in.m_star);
  const double ct = cn * law.tangential_damping_ratio;
  const double fn = fn_elastic - cn * vn;

  // tangential spring: history rotated into the current contact plane, length kept
  const Lane3 vt = axpy(-vn, n, in.v_rel);
  const double len2 = dot(tangential, tangential);
  const double normal_part = dot(n, tangential);
  const double proj2 = len2 - normal_part * normal_part;
  const double keep = proj2 > 0 ? std::sqrt(len2 / proj2) : 1.0;
  const Lane3 in_plane = axpy(-normal_part, n, tangential);
  Lane3 t = axpy(in.dt, vt, scaled(keep, in_plane));
  const double kt = 8.0 * law.g_star * sqrt_rd;  // S_t
  Lane3 ft = axpy(-kt, t, scaled(-ct, vt));
  const double ft_max = law.sliding_friction * fn_elastic;
  const double ft_len2 = dot(ft, ft);
  // sliding: the force sits on the Coulomb limit and the spring holds exactly that
  const bool sliding = ft_len2 > ft_max * ft_max;
  const double limit = sliding ? ft_max / std::sqrt(ft_len2) : 1.0;
  ft = scaled(limit, ft);
  const double spring = kt > 0 ? -1.0 / kt : 0.0;
  tangential = pick(sliding, scaled(spring, ft), t);

  LaneOutput out;
  out.force = axpy(fn, n, ft);
  out.normal_force = fn_elastic;

  // rolling resistance, on the relative rotation with its twist about the normal removed
  const Lane3 w_roll = axpy(-dot(n, in.w_rel), n, in.w_rel);
  const double torque_max = law.rolling_friction * in.r_star * fn_elastic;
  // cdt: |torque| = min(torque_max, i_cap |ω| / dt), against ω
  const double w_len2 = dot(w_roll, w_roll);
  const double by_limit = torque_max / std::sqrt(w_len2), by_spin = in.i_cap * in.inv_dt;
  const double per_w = w_len2 > 0 ? (by_spin < by_limit ? by_spin : by_limit) : 0.0;
  out.rolling_torque = scaled(-per_w, w_roll);
  if constexpr (kEpsd) {
    // epsd: elastic-plastic spring-dashpot; fully mobilised (at the limit) it has no damping
    const double kr = 2.25 * kn * law.rolling_friction * law.rolling_friction * in.r_star * in.r_star;
    Lane3 m = axpy(-dot(n, rolling), n, rolling);
    m = axpy(-kr * in.dt, w_roll, m);
    const double len = std::sqrt(dot(m, m));
    const bool mobilised = len > torque_max;
    m = scaled(mobilised ? torque_max / len : 1.0, m);
    const double cr = mobilised ? 0.0 : law.rolling_damping * 2.0 * std::sqrt(in.i_roll * kr);
    const Lane3 torque = axpy(-cr, w_roll, m);
    const bool on = law.epsd != 0;
    rolling = pick(on, m, rolling);
    out.rolling_torque = pick(on, torque, out.rolling_torque);
  }
  return out;
}

}  // namespace dem
