// Hertz-Mindlin (no slip) with rolling friction, as EDEM and LIGGGHTS define it
// (../shared/reference/validation.md). The law itself is hertz_mindlin_lane
// (contact_lane.hpp), on plain doubles; sphere pairs and plane/box walls run it in batches
// (contact_batch.hpp), mesh contacts one at a time through add_wall_contact below.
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

[[gnu::always_inline]] inline Lane3 lane(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
[[gnu::always_inline]] inline Vec3 vec(const Lane3& v) { return {v.x, v.y, v.z}; }

// One contact through the lane law, its history kept in h (the pair and wall loops evaluate
// whole batches of contacts instead, contact_batch.hpp).
[[gnu::always_inline]] inline LaneOutput hertz_mindlin(const PairLaw& law, const LaneInput& in, ContactHistory& h) {
  Lane3 tangential = lane(h.tangential), rolling = lane(h.rolling);
  const LaneOutput out = law.lane.epsd != 0 ? hertz_mindlin_lane<true>(law.lane, in, tangential, rolling)
                                            : hertz_mindlin_lane<false>(law.lane, in, tangential, rolling);
  h.tangential = vec(tangential);
  h.rolling = vec(rolling);
  return out;
}

// Sphere i against a rigid, immobile surface (plane, box face, mesh feature: R_j, m_j -> ∞);
// adds the force to f and the torque about the sphere centre to t.
[[gnu::always_inline]] inline void add_wall_contact(const Model& model, const State& s, std::int64_t i, const Vec3& normal,
                                                    double overlap, int wall_material, ContactHistory& h, Vec3& f, Vec3& t) {
  const std::int32_t b = s.sphere_body[i];
  const double r = s.sphere_radius[i];
  const Vec3& x = s.sphere_position[i];
  LaneInput in;
  in.normal = lane(normal);
  in.overlap = overlap;
  in.r_star = r;
  in.m_star = s.body_mass[b];
  const Vec3 contact = x - normal * (r - overlap / 2);
  in.v_rel = lane(s.velocity[b] + s.angular_velocity[b].cross(contact - s.position[b]));
  in.w_rel = lane(s.angular_velocity[b]);
  in.i_roll = s.body_inertia_min[b] + s.body_mass[b] * r * r;
  in.i_cap = s.body_inertia_min[b];
  in.dt = model.time_step;
  in.inv_dt = 1 / model.time_step;
  const LaneOutput out = hertz_mindlin(model.law(s.sphere_material[i], wall_material), in, h);
  const Vec3 force = vec(out.force);
  f += force;
  t += (contact - x).cross(force) + vec(out.rolling_torque);
}

}  // namespace dem
