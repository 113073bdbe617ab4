// Sphere–sphere contacts in columns, a batch at a time: the pair loop (step.cpp) finds the
// touching pairs and copies what the law needs into a batch; evaluate_contacts runs the force
// law over the whole batch in SIMD lanes; the pair loop then adds the results to the spheres
// in the batch's order (pair order, so sums are the same however the batches fall).
#pragma once
#include <cstdint>

namespace dem {

struct ContactBatch {
  static constexpr int kSize = 64;
  int n = 0;
  bool epsd = false;  // some contact in the batch has an epsd rolling law
  // who: the pair and its spheres (the pair loop's bookkeeping; the kernel reads none of it)
  std::int32_t pair[kSize], sphere_i[kSize], sphere_j[kSize];
  // in: centre i minus centre j, radii, body masses and smallest moments of inertia, body
  // velocity i minus j, body angular velocities, each sphere's centre from its body's
  alignas(64) double dx[kSize], dy[kSize], dz[kSize];
  alignas(64) double ri[kSize], rj[kSize], mi[kSize], mj[kSize], ii[kSize], ij[kSize];
  alignas(64) double dvx[kSize], dvy[kSize], dvz[kSize];
  alignas(64) double wix[kSize], wiy[kSize], wiz[kSize], wjx[kSize], wjy[kSize], wjz[kSize];
  alignas(64) double lix[kSize], liy[kSize], liz[kSize], ljx[kSize], ljy[kSize], ljz[kSize];
  // in: the pair's law (LaneLaw's fields)
  alignas(64) double e_star[kSize], g_star[kSize], damping[kSize], tangential_damping_ratio[kSize];
  alignas(64) double sliding_friction[kSize], rolling_friction[kSize], rolling_damping[kSize], law_epsd[kSize];
  // in and out: the tangential spring and the epsd rolling spring
  alignas(64) double tx[kSize], ty[kSize], tz[kSize], rx[kSize], ry[kSize], rz[kSize];
  // out: force on i at the contact, torques on i and on j about their own centres, overlap
  alignas(64) double fx[kSize], fy[kSize], fz[kSize];
  alignas(64) double tix[kSize], tiy[kSize], tiz[kSize], tjx[kSize], tjy[kSize], tjz[kSize];
  alignas(64) double overlap[kSize];
};

// Evaluates Hertz-Mindlin with rolling friction (contact_lane.hpp) for contacts [0, b.n)
// of the batch. The same arithmetic in every lane and instruction set (no fused multiply-add),
// so a contact's result does not depend on where in a batch it falls or on the CPU.
void evaluate_contacts(ContactBatch& b, double dt);

}  // namespace dem
