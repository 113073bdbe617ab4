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

#include "dem/contact_lane.hpp"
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

[[gnu::always_inline]] inline Lane3 lane(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
[[gnu::always_inline]] inline Vec3 vec(const Lane3& v) { return {v.x, v.y, v.z}; }

// One contact through the lane law (the pair loop evaluates whole batches of them,
// contact_batch.hpp).
[[gnu::always_inline]] inline ContactOutput hertz_mindlin(const PairLaw& law, const ContactInput& in, ContactHistory& h) {
  LaneInput li;
  li.normal = lane(in.normal);
  li.overlap = in.overlap;
  li.r_star = in.r_star;
  li.m_star = in.m_star;
  li.v_rel = lane(in.v_rel);
  li.w_rel = lane(in.w_rel);
  li.i_cap = in.i_cap;
  li.i_roll = in.i_roll;
  li.dt = in.dt;
  li.inv_dt = in.inv_dt;
  Lane3 tangential = lane(h.tangential), rolling = lane(h.rolling);
  const LaneOutput lo = law.lane.epsd != 0 ? hertz_mindlin_lane<true>(law.lane, li, tangential, rolling)
                                           : hertz_mindlin_lane<false>(law.lane, li, tangential, rolling);
  h.tangential = vec(tangential);
  h.rolling = vec(rolling);
  return {vec(lo.force), vec(lo.rolling_torque), lo.normal_force};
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
