// Contacts in columns, a batch at a time: the pair loop (step.cpp) finds the touching sphere
// pairs, and the wall loop the spheres touching walls, and copies what the law needs into a
// batch; evaluate_contacts runs the force law over the whole batch in SIMD lanes; the loops
// then add the results to the spheres in the batch's order (pair order, then wall order, so
// the sums are the same however the batches fall).
//
// A wall lane is a contact with an immobile partner of infinite radius and mass: its normal
// and overlap come from the wall's geometry, r* = R_i, m* = m_i, and the law uses none of the
// partner's columns (rj, mj, ij, wj, lj; the wall loop copies sphere i's radius, mass and
// inertia into rj, mj, ij, so that they stay finite and min(ri, rj) is the sphere's radius).
#pragma once
#include <cstdint>
#include <vector>

#include "dem/contact_lane.hpp"

namespace dem {

struct ContactBatch {
  static constexpr int kSize = 64;
  int n = 0;
  // the laws (PairLaw::lane for each pair of materials, as Model::law indexes them) and
  // whether any is epsd (the rolling-spring columns are then read and written)
  std::vector<LaneLaw> laws;
  bool epsd = false;
  // who: the pair and its spheres, or for a wall lane -1 - its wall history slot and -1
  // (the loops' bookkeeping; the kernel reads none of it)
  std::int32_t pair[kSize], sphere_i[kSize], sphere_j[kSize];
  std::int32_t law[kSize];  // index into laws
  // in: centre i minus centre j, radii, body masses and smallest moments of inertia, body
  // velocity i minus j, body angular velocities, each sphere's centre from its body's
  alignas(64) double dx[kSize], dy[kSize], dz[kSize];
  alignas(64) double ri[kSize], rj[kSize], mi[kSize], mj[kSize], ii[kSize], ij[kSize];
  alignas(64) double dvx[kSize], dvy[kSize], dvz[kSize];
  alignas(64) double wix[kSize], wiy[kSize], wiz[kSize], wjx[kSize], wjy[kSize], wjz[kSize];
  alignas(64) double lix[kSize], liy[kSize], liz[kSize], ljx[kSize], ljy[kSize], ljz[kSize];
  // in: 1 for a wall lane, whose d is the unit normal and whose overlap is given
  alignas(64) double wall[kSize], wall_overlap[kSize];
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

// Whether some lane of [0, b.n) may hold a worse overlap than `worst` (overlap / the smaller
// radius): one whose overlap is not below worst * min(ri, rj) * (1 - 1e-9) (a NaN is not),
// the test with which the step's tally of the worst overlap passes a lane by.
bool may_hold_worse_overlap(const ContactBatch& b, double worst);

}  // namespace dem
