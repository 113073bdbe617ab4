// Engine behaviour: determinism, instability reports, bodies leaving the domain.
#include <gtest/gtest.h>
#include <omp.h>

#include <set>

#include "core/error.hpp"
#include "dem/neighbours.hpp"
#include "dem/simulation.hpp"
#include "dem/step.hpp"
#include "snapshot/from_state.hpp"
#include "support/dem_cases.hpp"

using namespace dem_cases;

namespace {
// ~1200 spheres of two sizes falling into a box: enough to run every loop on several threads.
std::string pile() { return falling_pile(10, 40); }
}  // namespace

TEST(Engine, SameThreadCountGivesIdenticalResultsAndThreadsAgree) {
  const auto m = compile(pile());
  ASSERT_GT(m.bodies.size(), dem::kParallelMin);
  auto run = [&](int threads) {
    dem::State s = dem::initial_state(m);
    dem::RunOptions o;
    o.duration = 0.01;
    o.threads = threads;
    dem::run(m, s, o);
    return snapshot::final_csv(m, s);
  };
  const std::string a = run(2), b = run(2), c = run(1), d = run(3);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);  // per-pair forces gathered in a fixed order: independent of the thread count
  EXPECT_EQ(a, d);  // three shares: two boundaries, one share with neighbours on both sides
}

// The threads' shares cover every body once, in order, and a share's interior has no list
// partner in an earlier share, which is what lets its forces be finished before the barrier.
TEST(Engine, ThreadSharesCoverAllBodiesAndTheirInteriorsNeedNoOtherShare) {
  const auto m = compile(pile());
  dem::State s = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = 0.05;  // the lattice has fallen and packed
  o.threads = 1;
  dem::run(m, s, o);
  dem::rebuild_neighbours(m, s);
  std::size_t crossing = 0;  // listed pairs between two shares
  for (int threads : {2, 3, 5}) {
    dem::ensure_shares(s, threads);
    std::vector<int> owner(s.n_bodies(), -1);
    std::int64_t next = 0;
    for (int t = 0; t < threads; ++t) {
      const dem::WorkShare w = dem::share_of(s, t, threads);
      EXPECT_EQ(w.body_begin, next);
      EXPECT_LE(w.body_begin, w.inner_body);
      EXPECT_LE(w.inner_body, w.body_end);
      EXPECT_GT(w.body_end - w.body_begin, std::int64_t(s.n_bodies() / threads / 3)) << "share " << t << " of " << threads;
      EXPECT_EQ(w.sphere_begin, s.first_sphere[w.body_begin]);
      for (std::int64_t b = w.body_begin; b < w.body_end; ++b) owner[b] = t;
      next = w.body_end;
    }
    EXPECT_EQ(next, std::int64_t(s.n_bodies()));
    const auto& nl = s.neighbours;
    for (std::size_t i = 0; i < s.n_spheres(); ++i)
      for (std::int32_t p = nl.start[i]; p < nl.start[i + 1]; ++p) {
        const int bi = s.sphere_body[i], bj = s.sphere_body[nl.partner[p]];
        if (owner[bi] == owner[bj]) continue;
        ++crossing;
        ASSERT_LT(owner[bi], owner[bj]);  // partners come later in the order
        EXPECT_LT(bj, dem::share_of(s, owner[bj], threads).inner_body) << "body " << bj << " has a partner in share " << owner[bi];
      }
  }
  EXPECT_GT(crossing, 0u);

  // from this state, with touching pairs reaching into share boundaries (summed from the
  // per-pair slots) while interiors take theirs straight from the pair loop, 1 thread and
  // that many must still agree bit for bit
  // the fewest threads with a boundary sphere touched by two or more earlier spheres (with
  // one, any order of summation gives the same bits)
  int split = 0;
  for (int threads = 2; threads <= 12 && !split; ++threads) {
    dem::ensure_shares(s, threads);
    std::vector<int> touched(s.n_spheres(), 0);
    for (std::size_t i = 0; i < s.n_spheres() && !split; ++i)
      for (std::int32_t p = s.neighbours.start[i]; p < s.neighbours.start[i + 1]; ++p) {
        const std::int32_t j = s.neighbours.partner[p];
        if (s.neighbours.touching[p] && s.neighbours.boundary[j] && ++touched[j] == 2) split = threads;
      }
  }
  ASSERT_GT(split, 0) << "no boundary sphere is touched twice from earlier spheres";
  auto go_on = [&](int threads) {
    dem::State copy = s;
    dem::RunOptions more;
    more.duration = s.time + 0.002;
    more.threads = threads;
    more.resumed = true;
    dem::run(m, copy, more);
    return snapshot::final_csv(m, copy);
  };
  EXPECT_EQ(go_on(1), go_on(split)) << split << " threads";
}

namespace {
// m's state after `duration` on 2 threads (spheres have changed cells and been reordered),
// its list rebuilt at the positions of its last forces
dem::State fallen(const dem::Model& m, double duration) {
  dem::State s = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = duration;
  o.threads = 2;
  dem::run(m, s, o);
  dem::rebuild_neighbours(m, s);
  return s;
}

// The pile fallen and packed: balls only, whose partners are found in runs of cells, or with
// one two-sphere clump, which takes the search through body pairs.
std::pair<dem::Model, dem::State> packed_pile(bool with_clump) {
  const std::string clump = "[[shape]]\nname = \"pair\"\nmaterial = \"A\"\nspheres = [[-2e-4, 0.0, 0.0, 3e-4], [2e-4, 0.0, 0.0, 3e-4]]\n";
  dem::Model m = compile(pile() + (with_clump ? clump + particle("pair", 0.01, 0.003, 0.058) : ""));
  dem::State s = fallen(m, 0.05);
  return {std::move(m), std::move(s)};
}
}  // namespace

// The neighbour list holds every pair of spheres of different bodies within r_i + r_j + skin,
// each once (i < j), and no other.
TEST(Engine, NeighbourListHoldsEveryPairWithinReachOnce) {
  for (const bool with_clump : {false, true}) {
    SCOPED_TRACE(with_clump ? "with a clump" : "balls only");
    const auto [m, s] = packed_pile(with_clump);
    const SpherePairs listed = listed_pairs(s, [](std::int32_t i, std::int32_t j) { ADD_FAILURE() << "pair " << i << ", " << j << " listed twice or out of order"; });
    const SpherePairs expected = pairs_within(s, [&](std::size_t, std::size_t) { return m.skin; });
    EXPECT_GT(expected.size(), s.n_spheres());  // a packed pile: more pairs than spheres
    EXPECT_EQ(listed, expected);
  }
}

// The same for a pile of clumps only, whose candidates come from the body pairs whose
// bounding spheres are within the skin: with one skin and with per-sphere skins.
TEST(Engine, NeighbourListOfClumpsHoldsEveryPairWithinReachOnce) {
  for (const std::string skins : {"", "skin = 2.5e-4\nskin_min = 2e-5\nskin_steps = 50\n"}) {
    SCOPED_TRACE(skins.empty() ? "one skin" : "per-sphere skins");
    const dem::Model m = compile(falling_clumps(8, 12, skins));
    const dem::State s = fallen(m, 0.06);
    const auto& nl = s.neighbours;
    const SpherePairs listed = listed_pairs(s, [](std::int32_t i, std::int32_t j) { ADD_FAILURE() << "pair " << i << ", " << j << " listed twice or out of order"; });
    const SpherePairs expected = pairs_within(s, [&](std::size_t i, std::size_t j) {
      return m.per_sphere_skin() ? nl.half_skin[i] + nl.half_skin[j] : m.skin;
    });
    EXPECT_EQ(s.n_bodies(), 192u);
    EXPECT_GT(expected.size(), s.n_spheres() / (skins.empty() ? 1 : 4));  // landed and packed
    EXPECT_EQ(listed, expected);
  }
}

// A row lists the pairs touching at the build first, then the others, each group in partner
// order; the touching ones are those in contact where the last forces were taken (the
// history carried over), with or without a clump.
TEST(Engine, NeighbourListRowsHoldTheirTouchingPairsFirst) {
  for (const bool with_clump : {false, true}) {
    SCOPED_TRACE(with_clump ? "with a clump" : "balls only");
    const auto [m, s] = packed_pile(with_clump);
    const auto& nl = s.neighbours;
    std::size_t touching = 0, mixed_rows = 0;
    for (std::size_t i = 0; i < s.n_spheres(); ++i) {
      const std::int32_t a = nl.start[i], e = nl.start[i + 1];
      bool seen_apart = false, seen_touching = false;
      std::int32_t leading = a;  // where the row's run of touching pairs ends
      while (leading < e && nl.touching[leading]) ++leading;
      ASSERT_EQ(nl.touching_end.size(), s.n_spheres());
      EXPECT_EQ(nl.touching_end[i], leading) << "row " << i << ": the end of its touching pairs";
      for (std::int32_t p = a; p < e; ++p) {
        const std::size_t j = std::size_t(nl.partner[p]);
        const double reach = s.sphere_radius[i] + s.sphere_radius[j];
        const bool in_contact = (s.sphere_position[j] - s.sphere_position[i]).squaredNorm() < reach * reach;
        EXPECT_EQ(nl.touching[p] != 0, in_contact) << "pair " << i << ", " << j;
        if (nl.touching[p]) {
          EXPECT_FALSE(seen_apart) << "row " << i << ": a touching pair after one apart";
          ++touching, seen_touching = true;
        } else {
          seen_apart = true;
        }
        if (p > a && (nl.touching[p] != 0) == (nl.touching[p - 1] != 0))
          EXPECT_LT(nl.partner[p - 1], nl.partner[p]) << "row " << i << ": a group out of partner order";
      }
      mixed_rows += seen_apart && seen_touching;
    }
    // as a list read from a checkpoint gets them back
    dem::NeighbourList read = nl;
    read.touching_end.clear();
    dem::note_touching_ends(read);
    EXPECT_EQ(read.touching_end, nl.touching_end);
    EXPECT_GT(touching, s.n_spheres() / 4);  // a packed pile (552 contacts among 1,200 spheres)
    EXPECT_GT(mixed_rows, s.n_spheres() / 8);  // rows to order, not only rows of one kind (282)
  }
}

TEST(Engine, UnstableRunStopsNamingBodyTimeAndCause) {
  std::string t = pile();
  const auto p = t.find("time_step = ");
  t.replace(p, t.find('\n', p) - p, "time_step = 5e-4");
  const std::string msg = run_error(compile(t), 0.2);
  ASSERT_FALSE(msg.empty()) << "an unstable run went on";
  EXPECT_NE(msg.find("body "), std::string::npos) << msg;
  EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
  EXPECT_NE(msg.find("time step"), std::string::npos) << msg;
}

// The overlap guard (max_overlap): a pair driven into each other far too fast, among balls at
// rest apart, stops the run naming one of the two and the overlap beyond the limit; a ball
// driven into a wall the same, naming it.
TEST(Engine, AnOverlapBeyondTheLimitStopsTheRunNamingTheBody) {
  auto overlap_stop = [](const std::string& bodies) -> std::string {
    std::string t = simulation(1e-6, 0, 0, 0, 0.05) + material("A", 1000, 10e6, 0.25) + interaction("A", "A", 0.3, 0.5) +
                    sphere_shape("big", "A", 1e-3) + sphere_shape("small", "A", 5e-4) + bodies;
    t.insert(t.find("duration"), "max_overlap = 0.05\n");
    return run_error(compile(t), 0.002);
  };
  std::string rest;  // small balls at rest, 4 mm apart, far from the rest of the scene
  for (int k = 0; k < 10; ++k) rest += particle("small", -0.02 + 0.004 * k, 0.02, 0.01);
  // ids 1 and 2: a big and a small ball 1 mm apart at 20 m/s towards each other
  const std::string pair = particle("big", 0.0, 0.0, 0.01, 10, 0, 0) + particle("small", 0.0025, 0.0, 0.01, -10, 0, 0);
  const std::string e = overlap_stop(pair + rest);
  EXPECT_NE(e.find("overlaps a neighbour or wall by"), std::string::npos) << e;
  EXPECT_TRUE(e.rfind("body 1 ", 0) == 0 || e.rfind("body 2 ", 0) == 0) << e;
  const double percent = std::atof(e.substr(e.find(" by ") + 4).c_str());
  EXPECT_GT(percent, 5) << e;
  // ids 1-10 at rest above a floor, 11 a small ball at 30 m/s into it
  const std::string w = overlap_stop(plane(0, 0, 1, "A") + rest + particle("small", 0.0, -0.02, 0.0006, 0, 0, -30));
  EXPECT_EQ(w.rfind("body 11 overlaps a neighbour or wall by", 0), 0u) << w;
}

TEST(Engine, BodiesLeavingTheDomainAreRemovedAndCounted) {
  const auto m = compile(simulation(1e-5, 0, 0, 0, 0.01) + material("A", 1000, 10e6, 0.25) +
                         interaction("A", "A", 0.3, 0.5) + sphere_shape("ball", "A", 5e-4) +
                         particle("ball", 0, 0, 0.0, -1.0, 0, 0) + particle("ball", 0.005, 0, 0.0));
  dem::State s = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = 0.02;  // the first crosses the domain's side (x < -0.01) after 10 ms
  const auto r = dem::run(m, s, o);
  EXPECT_EQ(r.bodies_lost, 1);
  EXPECT_EQ(r.bodies, 1u);
}

// Balls in free flight, two sizes, spinning, in more than one of the drift's runs of balls
// (ball_drift.hpp): each follows its parabola and keeps its spin, and the run that holds a
// ball gone out of the domain (taken one ball at a time) does as the others.
TEST(Engine, BallsInFlightFollowTheirParabolasAndKeepTheirSpin) {
  std::string t = simulation(1e-5, 0, 0, -9.81, 0.1) + material("A", 1000, 10e6, 0.25) + interaction("A", "A", 0.3, 0.5) +
                  sphere_shape("big", "A", 5e-4) + sphere_shape("small", "A", 3.5e-4);
  struct Start {
    Eigen::Vector3d x, v, w;
  };
  std::vector<Start> starts;
  for (int i = 0; i < 27; ++i)
    for (int j = 0; j < 27; ++j) {
      const int k = int(starts.size());
      Start st{{-0.039 + 0.003 * i, -0.039 + 0.003 * j, 0.0},
               {0.01 * (k % 7) - 0.03, 0.02 * (k % 5) - 0.04, 0.1 * (k % 3)},
               {100.0 * (k % 11) - 500, 37.0 * (k % 4), -60.0 * (k % 9)}};
      if (k == 300) st.v.z() = 20;  // out of the domain (z = 0.1) after ~5 ms
      starts.push_back(st);
      t += particle(k % 2 ? "small" : "big", st.x.x(), st.x.y(), st.x.z(), st.v.x(), st.v.y(), st.v.z(), st.w.x(), st.w.y(),
                    st.w.z());
    }
  const auto m = compile(t);
  dem::State s = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = 0.01;
  const auto r = dem::run(m, s, o);
  EXPECT_EQ(r.bodies_lost, 1);
  const double time = s.time;
  const Eigen::Vector3d g(0, 0, -9.81);
  int checked = 0;
  for (std::size_t b = 0; b < s.n_bodies(); ++b) {
    const std::int64_t k = s.body_id[b] - 1;  // ids from 1, in the file's order
    ASSERT_GE(k, 0);
    ASSERT_LT(k, std::int64_t(starts.size()));
    if (k == 300) {
      EXPECT_FALSE(s.alive[b]);
      continue;
    }
    const Start& st = starts[std::size_t(k)];
    const Eigen::Vector3d x = st.x + st.v * time + 0.5 * g * time * time, v = st.v + g * time;
    EXPECT_LT((s.position[b] - x).norm(), 1e-12) << "ball " << k;
    EXPECT_LT((s.velocity[b] - v).norm(), 1e-12) << "ball " << k;
    EXPECT_LT((s.angular_velocity[b] - st.w).norm(), 1e-9 * (1 + st.w.norm())) << "ball " << k;
    const double angle = st.w.norm() * time;
    const Eigen::Quaterniond q =
        angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, st.w.normalized())) : Eigen::Quaterniond::Identity();
    EXPECT_LT(q.angularDistance(s.orientation[b]), 1e-9) << "ball " << k;
    ++checked;
  }
  EXPECT_EQ(checked, 27 * 27 - 1);
}

// The thread count may change between any two steps (the governor does so on a busy
// machine): a run whose count changes every few steps ends bit for bit where a fixed one does.
TEST(Engine, ChangingTheThreadCountBetweenStepsChangesNoResult) {
  const auto m = compile(pile());
  // from a packed bed (the lattice has fallen: every sphere in contact), so that the shares'
  // boundaries carry touching pairs
  dem::State packed = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = 0.05;
  o.threads = 1;
  dem::run(m, packed, o);
  auto run = [&](bool changing) {
    dem::State s = packed;
    for (int k = 0; k < 700; ++k) {  // 100 changes of count
      omp_set_num_threads(changing ? 1 + (k / 7) % 3 : 2);
      dem::step(m, s);
    }
    omp_set_num_threads(2);
    return snapshot::final_csv(m, s);
  };
  EXPECT_EQ(run(false), run(true));
}

// The run's work per sphere-step in its summary: a column of three balls, each overlapping
// the next by 1 % of a diameter and the lowest the floor, nothing else acting (no gravity,
// and the overlaps too small to part within the run): every step has two pair contacts and
// one wall contact, and the list holds the two touching pairs (the column's ends are two
// diameters apart, beyond the skin).
TEST(Engine, SummaryGivesContactsAndListedPairsPerSphereStep) {
  const double r = 5e-4, step_up = 2 * r * 0.99;
  const std::string t = simulation(1e-6) + material("A", 1000, 10e6, 0.25) + interaction("A", "A", 0.3, 0.5) +
                        sphere_shape("ball", "A", r) + plane(0, 0, 1, "A") + particle("ball", 0, 0, 0.99 * r) +
                        particle("ball", 0, 0, 0.99 * r + step_up) + particle("ball", 0, 0, 0.99 * r + 2 * step_up);
  const auto m = compile(t);
  ASSERT_LT(m.skin, 2 * r);
  dem::State s = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = 20 * m.time_step;
  o.threads = 1;
  const dem::RunSummary sum = dem::run(m, s, o);
  ASSERT_EQ(sum.steps, 20);
  EXPECT_DOUBLE_EQ(sum.contacts_per_sphere, 3.0 / 3.0);
  EXPECT_DOUBLE_EQ(sum.listed_pairs_per_sphere, 2.0 / 3.0);
}
