#include "dem/contact_batch.hpp"

#include "dem/contact_lane.hpp"

// Compiled with -fno-trapping-math (CMakeLists.txt) so that the law's guarded divisions
// become selects and the loop vectorises; -ffp-contract=off keeps every lane's arithmetic
// that of the scalar code.
namespace dem {
namespace {

template <bool kEpsd>
[[gnu::always_inline]] inline void evaluate(ContactBatch& b, double dt) {
  const double inv_dt = 1 / dt;
  const int n = b.n;
  const LaneLaw* const laws = b.laws.data();
#pragma GCC ivdep
  for (int k = 0; k < n; ++k) {
    const Lane3 d{b.dx[k], b.dy[k], b.dz[k]};
    const double ri = b.ri[k], rj = b.rj[k], mi = b.mi[k], mj = b.mj[k], ii = b.ii[k], ij = b.ij[k];
    const bool wall = b.wall[k] != 0;
    const double dist = std::sqrt(dot(d, d));
    const double reach = ri + rj, overlap = wall ? b.wall_overlap[k] : reach - dist;
    LaneInput in;
    in.normal = scaled(1 / dist, d);
    in.overlap = overlap;
    // r* = ri rj / (ri + rj) and m* = mi mj / (mi + mj) from one division
    const double q = 1 / (reach * (mi + mj));
    in.r_star = wall ? ri : ri * rj * (mi + mj) * q;
    in.m_star = wall ? mi : mi * mj * reach * q;
    // the contact point sits a_i inside sphere i along -n and a_j inside j along +n
    const double a_i = ri - overlap / 2, a_j = rj - overlap / 2;
    const Lane3 arm_i = axpy(-a_i, in.normal, {b.lix[k], b.liy[k], b.liz[k]});
    const Lane3 arm_j = axpy(a_j, in.normal, {b.ljx[k], b.ljy[k], b.ljz[k]});
    const Lane3 wi{b.wix[k], b.wiy[k], b.wiz[k]};
    const Lane3 wj = pick(wall, Lane3{}, {b.wjx[k], b.wjy[k], b.wjz[k]});
    const Lane3 spin_i = cross(wi, arm_i), spin_j = cross(wj, arm_j);
    in.v_rel = {b.dvx[k] + spin_i.x - spin_j.x, b.dvy[k] + spin_i.y - spin_j.y, b.dvz[k] + spin_i.z - spin_j.z};
    in.w_rel = {wi.x - wj.x, wi.y - wj.y, wi.z - wj.z};
    in.i_cap = wall ? ii : ii * ij / (ii + ij);
    if constexpr (kEpsd) {
      const double a = ii + mi * ri * ri, c = ij + mj * rj * rj;
      in.i_roll = wall ? a : a * c / (a + c);
    }
    in.dt = dt;
    in.inv_dt = inv_dt;
    const LaneLaw& law = laws[b.law[k]];
    Lane3 t{b.tx[k], b.ty[k], b.tz[k]}, r{b.rx[k], b.ry[k], b.rz[k]};
    const LaneOutput out = hertz_mindlin_lane<kEpsd>(law, in, t, r);
    // torques about the spheres' own centres (the body sum adds the lever arms): the arms
    // from the centres are -a_i n and +a_j n, so both are multiples of n × F
    const Lane3 n_cross_f = cross(in.normal, out.force);
    b.fx[k] = out.force.x, b.fy[k] = out.force.y, b.fz[k] = out.force.z;
    b.tix[k] = out.rolling_torque.x - a_i * n_cross_f.x;
    b.tiy[k] = out.rolling_torque.y - a_i * n_cross_f.y;
    b.tiz[k] = out.rolling_torque.z - a_i * n_cross_f.z;
    b.tjx[k] = -a_j * n_cross_f.x - out.rolling_torque.x;
    b.tjy[k] = -a_j * n_cross_f.y - out.rolling_torque.y;
    b.tjz[k] = -a_j * n_cross_f.z - out.rolling_torque.z;
    b.tx[k] = t.x, b.ty[k] = t.y, b.tz[k] = t.z;
    if constexpr (kEpsd) b.rx[k] = r.x, b.ry[k] = r.y, b.rz[k] = r.z;
    b.overlap[k] = overlap;
  }
}

// one clone per instruction set; the loader picks the widest the CPU has
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void evaluate_plain(ContactBatch& b, double dt) {
  evaluate<false>(b, dt);
}
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void evaluate_epsd(ContactBatch& b, double dt) {
  evaluate<true>(b, dt);
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) bool worse_clone(const ContactBatch& b, double worst) {
  int any = 0;
  for (int k = 0; k < b.n; ++k) {
    const double radius = b.ri[k] < b.rj[k] ? b.ri[k] : b.rj[k];  // (std::min's choice for equal radii alike)
    any |= int(!(b.overlap[k] < worst * radius * (1 - 1e-9)));
  }
  return any != 0;
}

}  // namespace

bool may_hold_worse_overlap(const ContactBatch& b, double worst) { return worse_clone(b, worst); }

void evaluate_contacts(ContactBatch& b, double dt) {
  if (b.epsd)
    evaluate_epsd(b, dt);
  else
    evaluate_plain(b, dt);
}

}  // namespace dem
