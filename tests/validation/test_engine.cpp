// Engine behaviour: determinism, instability reports, bodies leaving the domain.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dem/simulation.hpp"
#include "snapshot/from_state.hpp"
#include "support/dem_cases.hpp"

using namespace dem_cases;

namespace {
// ~1200 spheres of two sizes on a jittered lattice falling into a box: enough to run every
// loop on several threads.
std::string pile() {
  std::string t = simulation(2e-6, 0, 0, -9.81, 0.1) + material("A", 1000, 10e6, 0.25) + material("W", 1190, 100e6, 0.25) +
                  interaction("A", "A", 0.3, 0.5, 0.05, "cdt") + interaction("A", "W", 0.3, 0.4, 0.05, "cdt") +
                  sphere_shape("big", "A", 5e-4) + sphere_shape("small", "A", 3.5e-4) +
                  "[[wall]]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.02, 0.006, 0.06]\nopen = [\"z+\"]\nmaterial = \"W\"\n";
  int k = 0;
  for (int iz = 0; iz < 40; ++iz)
    for (int iy = 0; iy < 3; ++iy)
      for (int ix = 0; ix < 10; ++ix, ++k)
        t += particle(k % 3 ? "big" : "small", 0.001 + 0.0019 * ix + 1e-5 * (k % 7), 0.001 + 0.0019 * iy,
                      0.002 + 0.0013 * iz, 0, 0, -0.2);
  return t;
}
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
  const std::string a = run(2), b = run(2), c = run(1);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);  // per-pair forces gathered in a fixed order: independent of the thread count
}

TEST(Engine, UnstableRunStopsNamingBodyTimeAndCause) {
  std::string t = pile();
  const auto p = t.find("time_step = ");
  t.replace(p, t.find('\n', p) - p, "time_step = 5e-4");
  const auto m = compile(t);
  dem::State s = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = 0.2;
  try {
    dem::run(m, s, o);
    FAIL() << "an unstable run went on";
  } catch (const core::RunError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("body "), std::string::npos) << msg;
    EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("time step"), std::string::npos) << msg;
  }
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
