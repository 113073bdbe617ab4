// Per-sphere skins (simulation.skin_min): each sphere's skin set from its speed at the build.
// The list must still hold every touching pair at every step, agree for any thread count and
// resume bit for bit; with the same contacts the physics is that of one skin.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "dem/neighbours.hpp"
#include "dem/simulation.hpp"
#include "dem/step.hpp"
#include "snapshot/checkpoint.hpp"
#include "snapshot/from_state.hpp"
#include "support/dem_cases.hpp"
#include "support/paths.hpp"

using namespace dem_cases;

namespace {

std::string pile(int nx, int nz, const std::string& skins, const std::string& shapes = "") { return falling_pile(nx, nz, skins, shapes); }

const std::string kSkins = "skin = 2.5e-4\nskin_min = 2e-5\nskin_steps = 50\n";

dem::State run_for(const dem::Model& m, double duration, int threads) {
  dem::State s = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = duration;
  o.threads = threads;
  o.adapt_threads = false;
  dem::run(m, s, o);
  return s;
}

}  // namespace

// At a build each sphere's half skin is its speed times skin_steps steps, between half of
// skin_min and half of skin, and the list holds exactly the pairs closer than r_i + r_j plus
// their two half skins: for balls (found in runs of cells) and with a clump (through body pairs).
TEST(PerSphereSkin, ListHoldsEveryPairWithinTheirTwoHalfSkins) {
  const std::string clump = "[[shape]]\nname = \"pair\"\nmaterial = \"A\"\nspheres = [[-2e-4, 0.0, 0.0, 3e-4], [2e-4, 0.0, 0.0, 3e-4]]\n";
  for (const bool with_clump : {false, true}) {
    SCOPED_TRACE(with_clump ? "with a clump" : "balls only");
    const auto m = compile(pile(10, 40, kSkins, with_clump ? clump : "") + (with_clump ? particle("pair", 0.01, 0.003, 0.058) : ""));
    ASSERT_TRUE(m.per_sphere_skin());
    dem::State s = run_for(m, 0.03, 2);  // part fallen and at rest, part still falling
    dem::rebuild_neighbours(m, s);
    const auto& nl = s.neighbours;
    ASSERT_EQ(nl.half_skin.size(), s.n_spheres());
    int narrowest = 0, wider = 0, widest = 0;
    for (std::size_t i = 0; i < s.n_spheres(); ++i) {
      const std::int32_t b = s.sphere_body[i];
      const dem::Vec3 v = s.velocity[b] + s.angular_velocity[b].cross(s.sphere_position[i] - s.position[b]);
      const double lo = 0.5 * m.skin_min, hi = 0.5 * m.skin;
      EXPECT_EQ(nl.half_skin[i], std::clamp(v.norm() * (m.time_step * 50), lo, hi)) << i;
      narrowest += nl.half_skin[i] == lo;
      widest += nl.half_skin[i] == hi;
      wider += nl.half_skin[i] > lo;
    }
    EXPECT_GT(narrowest, 100);  // the bed
    EXPECT_GT(wider, 100);      // the spheres still falling
    EXPECT_LT(widest, wider);
    const SpherePairs listed = listed_pairs(s, [](std::int32_t i, std::int32_t j) { ADD_FAILURE() << "pair " << i << ", " << j << " listed twice or out of order"; });
    const SpherePairs expected = pairs_within(s, [&](std::size_t i, std::size_t j) { return nl.half_skin[i] + nl.half_skin[j]; });
    EXPECT_GT(expected.size(), s.n_spheres() / 4);
    EXPECT_EQ(listed, expected);
  }
}

// Between builds every sphere stays within its own half skin of where the list was built, so
// no touching pair is ever missing from the list: checked after every step of a pour (the
// lattice falling, landing and settling), with skins of 5 steps to make the list tight and
// its builds many.
TEST(PerSphereSkin, NoTouchingPairIsEverMissingFromTheList) {
  const auto m = compile(pile(8, 12, "skin = 2.5e-4\nskin_min = 1e-5\nskin_steps = 5\n"));
  dem::State s = dem::initial_state(m);
  const std::int64_t steps = 25000;  // 50 ms: the lattice has landed
  std::int64_t touching = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    dem::step(m, s);
    const auto& nl = s.neighbours;
    const std::size_t n = s.n_spheres();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const double reach = s.sphere_radius[i] + s.sphere_radius[j];
        if ((s.sphere_position[j] - s.sphere_position[i]).squaredNorm() >= reach * reach) continue;
        ++touching;
        const auto first = nl.partner.begin() + nl.start[i], last = nl.partner.begin() + nl.start[i + 1];
        ASSERT_NE(std::find(first, last, std::int32_t(j)), last) << "step " << k << ": touching pair " << i << ", " << j << " not listed";
      }
  }
  EXPECT_GT(touching, steps * std::int64_t(s.n_spheres()) / 8);  // the lattice landed: many contacts
  EXPECT_GT(s.neighbours.builds, 100);
}

TEST(PerSphereSkin, ThreadCountsAgreeBitForBit) {
  const auto m = compile(pile(10, 40, kSkins));
  ASSERT_GT(m.bodies.size(), dem::kParallelMin);
  const std::string a = snapshot::final_csv(m, run_for(m, 0.01, 1));
  EXPECT_EQ(a, snapshot::final_csv(m, run_for(m, 0.01, 2)));
  EXPECT_EQ(a, snapshot::final_csv(m, run_for(m, 0.01, 3)));
}

// The skins travel in the checkpoint: a run resumed from one goes on as if never stopped.
TEST(PerSphereSkin, ACheckpointResumesBitForBit) {
  const auto m = compile(pile(10, 40, kSkins));
  const dem::State straight = run_for(m, 0.008, 2);
  dem::State first = run_for(m, 0.004, 2);
  ASSERT_EQ(first.neighbours.half_skin.size(), first.n_spheres());
  const auto file = testing_support::scratch("per-sphere-skin") / "checkpoint.bin";
  snapshot::write_checkpoint(file, {}, first);
  auto [rec, resumed] = snapshot::read_checkpoint(file);
  EXPECT_EQ(resumed.neighbours.half_skin, first.neighbours.half_skin);
  dem::RunOptions o;
  o.duration = 0.008;
  o.threads = 2;
  o.adapt_threads = false;
  o.resumed = true;
  dem::run(m, resumed, o);
  EXPECT_EQ(snapshot::final_csv(m, resumed), snapshot::final_csv(m, straight));
}

// The same pour with one skin and with per-sphere skins: the same contacts at every step, so
// the same motion up to the order of the force sums (the bodies are sorted at other builds):
// every body within a nanometre and its speed within 1e-6 m/s after 8 ms of falling, with
// far fewer listed pairs per sphere.
TEST(PerSphereSkin, MovesTheBodiesAsOneSkinDoesWithFewerListedPairs) {
  const auto one = compile(pile(10, 40, "skin = 2.5e-4\n"));
  const auto per = compile(pile(10, 40, kSkins));
  ASSERT_FALSE(one.per_sphere_skin());
  auto run = [](const dem::Model& m, dem::RunSummary& sum) {
    dem::State s = dem::initial_state(m);
    dem::RunOptions o;
    o.duration = 0.008;
    o.threads = 2;
    o.adapt_threads = false;
    sum = dem::run(m, s, o);
    return s;
  };
  dem::RunSummary sum_one, sum_per;
  const dem::State a = run(one, sum_one), b = run(per, sum_per);
  EXPECT_NEAR(sum_per.contacts_per_sphere / sum_one.contacts_per_sphere, 1, 1e-6);
  EXPECT_LT(sum_per.listed_pairs_per_sphere, 0.7 * sum_one.listed_pairs_per_sphere);
  std::map<std::int64_t, std::size_t> where;
  for (std::size_t k = 0; k < b.n_bodies(); ++k) where[b.body_id[k]] = k;
  ASSERT_EQ(a.n_bodies(), b.n_bodies());
  double moved = 0, speed = 0;
  for (std::size_t k = 0; k < a.n_bodies(); ++k) {
    const std::size_t q = where.at(a.body_id[k]);
    moved = std::max(moved, (a.position[k] - b.position[q]).norm());
    speed = std::max(speed, (a.velocity[k] - b.velocity[q]).norm());
  }
  EXPECT_LT(moved, 1e-9);
  EXPECT_LT(speed, 1e-6);
}
