// The batched force law (contact_batch.hpp): a contact's result does not depend on its lane
// or on how full the batch is (the kernel's SIMD body and its remainder compute alike), and
// a pair lane gives what the one-contact law gives for the same contact.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dem/contact_batch.hpp"
#include "dem/contact_law.hpp"

namespace {

struct Contact {
  dem::Vec3 d, dv, wi, wj, li, lj, tangential, rolling;
  double ri, rj, mi, mj, ii, ij;
};

std::vector<Contact> random_contacts(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), pos(0.5, 1.5);
  std::vector<Contact> out;
  for (int k = 0; k < n; ++k) {
    Contact c;
    c.ri = 5e-4 * pos(rng), c.rj = 5e-4 * pos(rng);
    const double dist = (c.ri + c.rj) * (1 - 0.02 * pos(rng));  // 1-3 % overlap
    c.d = dem::Vec3(u(rng), u(rng), u(rng)).normalized() * dist;
    c.mi = 5e-7 * pos(rng), c.mj = 5e-7 * pos(rng), c.ii = 5e-14 * pos(rng), c.ij = 5e-14 * pos(rng);
    c.dv = dem::Vec3(u(rng), u(rng), u(rng)) * 0.3;
    c.wi = dem::Vec3(u(rng), u(rng), u(rng)) * 300, c.wj = dem::Vec3(u(rng), u(rng), u(rng)) * 300;
    c.li = k % 3 ? dem::Vec3(dem::Vec3::Zero()) : dem::Vec3(dem::Vec3(u(rng), u(rng), u(rng)) * 1e-4);
    c.lj = k % 3 ? dem::Vec3(dem::Vec3::Zero()) : dem::Vec3(dem::Vec3(u(rng), u(rng), u(rng)) * 1e-4);
    c.tangential = k % 4 ? dem::Vec3(dem::Vec3(u(rng), u(rng), u(rng)) * 1e-6) : dem::Vec3(dem::Vec3::Zero());  // some sliding
    c.rolling = dem::Vec3(u(rng), u(rng), u(rng)) * 1e-9;
    out.push_back(c);
  }
  return out;
}

void put(dem::ContactBatch& b, int k, const Contact& c) {
  b.wall[k] = 0, b.law[k] = 0;
  b.dx[k] = c.d.x(), b.dy[k] = c.d.y(), b.dz[k] = c.d.z();
  b.ri[k] = c.ri, b.rj[k] = c.rj, b.mi[k] = c.mi, b.mj[k] = c.mj, b.ii[k] = c.ii, b.ij[k] = c.ij;
  b.dvx[k] = c.dv.x(), b.dvy[k] = c.dv.y(), b.dvz[k] = c.dv.z();
  b.wix[k] = c.wi.x(), b.wiy[k] = c.wi.y(), b.wiz[k] = c.wi.z();
  b.wjx[k] = c.wj.x(), b.wjy[k] = c.wj.y(), b.wjz[k] = c.wj.z();
  b.lix[k] = c.li.x(), b.liy[k] = c.li.y(), b.liz[k] = c.li.z();
  b.ljx[k] = c.lj.x(), b.ljy[k] = c.lj.y(), b.ljz[k] = c.lj.z();
  b.tx[k] = c.tangential.x(), b.ty[k] = c.tangential.y(), b.tz[k] = c.tangential.z();
  b.rx[k] = c.rolling.x(), b.ry[k] = c.rolling.y(), b.rz[k] = c.rolling.z();
}

// force, both torques and both springs of lane k
std::array<double, 15> result(const dem::ContactBatch& b, int k) {
  return {b.fx[k], b.fy[k], b.fz[k], b.tix[k], b.tiy[k], b.tiz[k], b.tjx[k], b.tjy[k], b.tjz[k],
          b.tx[k], b.ty[k], b.tz[k], b.rx[k], b.ry[k], b.rz[k]};
}

dem::PairLaw law_of(dem::RollingModel model) {
  dem::Material m;
  m.density = 1000, m.shear_modulus = 1e7, m.poisson_ratio = 0.25;
  dem::PairLaw law;
  law.restitution = 0.3, law.sliding_friction = 0.5, law.rolling_friction = 0.05, law.rolling_model = model;
  dem::convert_pair_law(law, m, m);
  return law;
}

class ContactBatchLaws : public ::testing::TestWithParam<dem::RollingModel> {};

constexpr double kDt = 2e-6;

// A full batch of the contacts (in lane order) under one law, evaluated.
std::unique_ptr<dem::ContactBatch> evaluated(const std::vector<Contact>& contacts, const dem::PairLaw& law) {
  auto batch = std::make_unique<dem::ContactBatch>();
  batch->laws = {law.lane};
  batch->epsd = law.lane.epsd != 0;
  batch->n = dem::ContactBatch::kSize;
  for (int k = 0; k < batch->n; ++k) put(*batch, k, contacts[k]);
  dem::evaluate_contacts(*batch, kDt);
  return batch;
}

TEST_P(ContactBatchLaws, AContactsResultDoesNotDependOnItsLaneOrHowFullTheBatchIs) {
  const auto contacts = random_contacts(dem::ContactBatch::kSize, 7);
  const auto batch = evaluated(contacts, law_of(GetParam()));
  std::vector<std::array<double, 15>> full;
  for (int k = 0; k < batch->n; ++k) full.push_back(result(*batch, k));
  // reversed and in part-filled batches of odd sizes (the kernel's remainder lanes)
  for (int size : {1, 3, 13, 37}) {
    for (int first = 0; first < dem::ContactBatch::kSize; first += size) {
      const int n = std::min(size, dem::ContactBatch::kSize - first);
      batch->n = n;
      for (int k = 0; k < n; ++k) put(*batch, n - 1 - k, contacts[first + k]);
      dem::evaluate_contacts(*batch, kDt);
      for (int k = 0; k < n; ++k)
        ASSERT_EQ(result(*batch, n - 1 - k), full[first + k]) << "contact " << first + k << " in a batch of " << n;
    }
  }
}

TEST_P(ContactBatchLaws, APairLaneGivesWhatTheOneContactLawGives) {
  const auto contacts = random_contacts(dem::ContactBatch::kSize, 11);
  const dem::PairLaw law = law_of(GetParam());
  const auto batch = evaluated(contacts, law);
  const double dt = kDt;
  for (int k = 0; k < batch->n; ++k) {
    const Contact& c = contacts[k];
    // the same contact written out: normal, overlap, contact point, relative motion
    const double dist = c.d.norm(), overlap = c.ri + c.rj - dist;
    const dem::Vec3 normal = c.d / dist;
    const double a_i = c.ri - overlap / 2, a_j = c.rj - overlap / 2;
    dem::LaneInput in;
    in.normal = dem::lane(normal);
    in.overlap = overlap;
    in.r_star = c.ri * c.rj / (c.ri + c.rj);
    in.m_star = c.mi * c.mj / (c.mi + c.mj);
    in.v_rel = dem::lane(c.dv + c.wi.cross(c.li - a_i * normal) - c.wj.cross(c.lj + a_j * normal));
    in.w_rel = dem::lane(c.wi - c.wj);
    in.i_cap = c.ii * c.ij / (c.ii + c.ij);
    const double ai = c.ii + c.mi * c.ri * c.ri, aj = c.ij + c.mj * c.rj * c.rj;
    in.i_roll = ai * aj / (ai + aj);
    in.dt = dt, in.inv_dt = 1 / dt;
    dem::ContactHistory h{c.tangential, c.rolling};
    const dem::LaneOutput out = dem::hertz_mindlin(law, in, h);
    const dem::Vec3 force = dem::vec(out.force), rolling_torque = dem::vec(out.rolling_torque);
    const dem::Vec3 f(batch->fx[k], batch->fy[k], batch->fz[k]);
    const dem::Vec3 ti(batch->tix[k], batch->tiy[k], batch->tiz[k]);
    const dem::Vec3 want_ti = rolling_torque + (-a_i * normal).cross(force);
    EXPECT_LT((f - force).norm(), 1e-12 * force.norm()) << "contact " << k;
    EXPECT_LT((ti - want_ti).norm(), 1e-12 * (want_ti.norm() + 1e-30)) << "contact " << k;
    EXPECT_LT((dem::Vec3(batch->tx[k], batch->ty[k], batch->tz[k]) - h.tangential).norm(), 1e-12 * h.tangential.norm())
        << "contact " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(RollingModels, ContactBatchLaws,
                         ::testing::Values(dem::RollingModel::Cdt, dem::RollingModel::Epsd, dem::RollingModel::None),
                         [](const auto& info) { return std::string(dem::to_string(info.param)); });

}  // namespace
