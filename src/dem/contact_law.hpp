// Hertz-Mindlin (no slip) with rolling friction, as EDEM and LIGGGHTS define it
// (../shared/reference/validation.md). One small evaluator; the loops over sphere pairs and
// sphere-wall contacts call it with the same inputs.
//
// Two deliberate choices (validation.md explains why they matter):
// - The total normal force may turn slightly attractive at the very end of a contact
//   (LIGGGHTS's `limitForce off`): only then does the damping reproduce the input
//   restitution exactly.
// - The Coulomb limit and the rolling-friction torque use the ELASTIC normal force. The
//   damping impulse integrates to zero over a contact (its coefficient depends on overlap
//   only), so friction impulses then equal rigid-body impact theory's μ·J_n exactly.
#pragma once
#include <cmath>

#include "dem/model.hpp"
#include "dem/state.hpp"

namespace dem {

struct ContactInput {
  Vec3 normal;          // unit, from j towards i
  double overlap = 0;   // > 0
  double r_star = 0;    // effective radius (R_j -> ∞ for a wall)
  double m_star = 0;    // effective mass (m_j -> ∞ for a wall)
  Vec3 v_rel;           // velocity of i's surface minus j's at the contact point
  Vec3 w_rel;           // angular velocity of i minus j
  // rolling inertias, only the one the law's rolling model uses need be set:
  double i_roll = 0;    // effective rolling inertia (Iwashita & Oda): epsd damping
  double i_cap = 0;     // (1/I_i + 1/I_j)^-1: cdt may not reverse the relative spin in a step
  double dt = 0, inv_dt = 0;
};

struct ContactOutput {
  Vec3 force;           // on i, at the contact point
  Vec3 rolling_torque;  // on i (j receives the opposite)
  double normal_force = 0;
};

[[gnu::always_inline]] inline ContactOutput hertz_mindlin(const PairLaw& law, const ContactInput& in, ContactHistory& h) {
  constexpr double k_damp = 1.8257418583505538;  // 2 sqrt(5/6)
  ContactOutput out;
  const Vec3& n = in.normal;
  const double sqrt_rd = std::sqrt(in.r_star * in.overlap);
  const double kn = 2.0 * law.e_star * sqrt_rd;                  // S_n
  const double fn_elastic = (2.0 / 3.0) * kn * in.overlap;       // 4/3 E* sqrt(R*) δ^3/2
  const double vn = in.v_rel.dot(n);
  const double cn = -k_damp * law.beta * std::sqrt(kn * in.m_star);
  const double ct = cn * law.tangential_damping_ratio;  // sqrt(S_t / S_n) = sqrt(4 G* / E*)
  const double fn = fn_elastic - cn * vn;
  out.normal_force = fn_elastic;

  // tangential spring: history rotated into the current contact plane, length kept
  const Vec3 vt = in.v_rel - vn * n;
  const double len2 = h.tangential.squaredNorm();
  if (len2 > 0) {
    const double normal_part = n.dot(h.tangential);
    h.tangential -= n * normal_part;
    const double proj2 = len2 - normal_part * normal_part;
    if (proj2 > 0) h.tangential *= std::sqrt(len2 / proj2);
  }
  h.tangential += vt * in.dt;
  const double kt = 8.0 * law.g_star * sqrt_rd;                  // S_t
  Vec3 ft = -kt * h.tangential - ct * vt;
  const double ft_max = law.sliding_friction * fn_elastic;
  const double ft_len2 = ft.squaredNorm();
  if (ft_len2 > ft_max * ft_max) {
    // sliding: the force sits on the Coulomb limit and the spring holds exactly that
    ft *= ft_max / std::sqrt(ft_len2);
    h.tangential = kt > 0 ? Vec3(ft * (-1.0 / kt)) : Vec3::Zero();
  }
  out.force = fn * n + ft;

  // rolling resistance, on the relative rotation with its twist about the normal removed
  out.rolling_torque.setZero();
  if (law.rolling_model == RollingModel::None || law.rolling_friction <= 0) return out;
  const Vec3 w_roll = in.w_rel - n * n.dot(in.w_rel);
  const double torque_max = law.rolling_friction * in.r_star * fn_elastic;
  if (law.rolling_model == RollingModel::Cdt) {
    // |torque| = min(torque_max, i_cap |ω| / dt), against ω
    const double w_len2 = w_roll.squaredNorm();
    if (w_len2 > 0) out.rolling_torque = -std::min(torque_max / std::sqrt(w_len2), in.i_cap * in.inv_dt) * w_roll;
  } else {  // epsd: elastic-plastic spring-dashpot
    const double kr = 2.25 * kn * law.rolling_friction * law.rolling_friction * in.r_star * in.r_star;
    h.rolling -= n * n.dot(h.rolling);
    h.rolling -= kr * w_roll * in.dt;
    const double len = h.rolling.norm();
    if (len > torque_max) {
      h.rolling *= torque_max / len;  // fully mobilised: no damping
      out.rolling_torque = h.rolling;
    } else {
      const double cr = law.rolling_damping * 2.0 * std::sqrt(in.i_roll * kr);
      out.rolling_torque = h.rolling - cr * w_roll;
    }
  }
  return out;
}

// Sphere i against a rigid, immobile surface (plane, box face, mesh feature: R_j, m_j -> ∞);
// adds the force to f and the torque about the sphere centre to t.
[[gnu::always_inline]] inline void add_wall_contact(const Model& model, const State& s, std::int64_t i, const Vec3& normal,
                                                    double overlap, int wall_material, ContactHistory& h, Vec3& f, Vec3& t) {
  const std::int32_t b = s.sphere_body[i];
  const double r = s.sphere_radius[i];
  const Vec3& x = s.sphere_position[i];
  ContactInput in;
  in.normal = normal;
  in.overlap = overlap;
  in.r_star = r;
  in.m_star = s.body_mass[b];
  const Vec3 contact = x - normal * (r - overlap / 2);
  in.v_rel = s.velocity[b] + s.angular_velocity[b].cross(contact - s.position[b]);
  in.w_rel = s.angular_velocity[b];
  in.i_roll = s.body_inertia_min[b] + s.body_mass[b] * r * r;
  in.i_cap = s.body_inertia_min[b];
  in.dt = model.time_step;
  in.inv_dt = 1 / model.time_step;
  const auto out = hertz_mindlin(model.law(s.sphere_material[i], wall_material), in, h);
  f += out.force;
  t += (contact - x).cross(out.force) + out.rolling_torque;
}

}  // namespace dem
