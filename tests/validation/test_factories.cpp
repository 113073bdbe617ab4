// Factories and the settled stop.
#include <cmath>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dem/factory.hpp"
#include "dem/simulation.hpp"
#include "support/dem_cases.hpp"

using namespace dem_cases;

namespace {

std::string base(double gz = -9.81) {
  return simulation(2e-6, 0, 0, gz, 0.1) + material("M", 1000, 10e6, 0.25) + material("W", 1190, 100e6, 0.25) +
         interaction("M", "M", 0.3, 0.5, 0.05, "cdt") + interaction("M", "W", 0.3, 0.4, 0.05, "cdt") +
         sphere_shape("ball", "M", 5e-4) +
         "[[shape]]\nname = \"c5\"\nmaterial = \"M\"\nspheres = [[0.0, 0.0, 0.0, 4e-4], [4e-4, 0.0, 0.0, 3e-4], "
         "[-4e-4, 0.0, 0.0, 3e-4], [0.0, 3.5e-4, 0.0, 3e-4], [0.0, 0.0, 3.5e-4, 3e-4]]\n" +
         "[[wall]]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.05, 0.016, 0.05]\nopen = [\"z+\"]\nmaterial = \"W\"\n";
}

std::string factory(const std::string& mix, const std::string& rate, const std::string& extra = "",
                    const std::string& region = "{ type = \"box\", min = [0.001, 0.001, 0.02], max = [0.049, 0.015, 0.049] }") {
  return "[[factory]]\nregion = " + region + "\nmix = " + mix + "\nrate = " + rate + "\nvelocity = [0.0, 0.0, -0.5]\n" + extra;
}

double min_gap(const dem::State& s) {
  double worst = 1;
  for (std::size_t i = 0; i < s.n_spheres(); ++i)
    for (std::size_t j = i + 1; j < s.n_spheres(); ++j) {
      if (s.sphere_body[i] == s.sphere_body[j]) continue;
      worst = std::min(worst, (s.sphere_position[i] - s.sphere_position[j]).norm() - s.sphere_radius[i] - s.sphere_radius[j]);
    }
  return worst;
}

}  // namespace

TEST(Factories, OncePlacesEveryBodyInsideWithoutOverlap) {
  const auto m = compile(base() + factory("[{ shape = \"ball\", count = 1500 }, { shape = \"c5\", count = 300 }]", "\"once\""));
  dem::State s = dem::initial_state(m);
  dem::run_factories(m, s);
  ASSERT_EQ(s.n_bodies(), 1800u);
  int balls = 0;
  for (std::size_t b = 0; b < s.n_bodies(); ++b) {
    balls += s.body_shape[b] == 0;
    const double br = m.shapes[s.body_shape[b]].bounding_radius;
    EXPECT_TRUE((s.position[b].array() >= dem::Vec3(0.001, 0.001, 0.02).array() + br - 1e-12).all());
    EXPECT_TRUE((s.position[b].array() <= dem::Vec3(0.049, 0.015, 0.049).array() - br + 1e-12).all());
    EXPECT_EQ(s.velocity[b], dem::Vec3(0, 0, -0.5));
  }
  EXPECT_EQ(balls, 1500);
  EXPECT_GE(min_gap(s), 0.0);
  EXPECT_TRUE(dem::factories_finished(s));
}

TEST(Factories, MassFractionsBecomeCounts) {
  // 50:50 by mass, 1 g in all: each ball is 5.236e-7 kg
  const auto m = compile(base() + factory("[{ shape = \"ball\", mass_fraction = 0.5 }, { shape = \"c5\", mass_fraction = 0.5 }]",
                                          "\"once\"", "total_mass = 1e-3\n"));
  ASSERT_EQ(m.factories.size(), 1u);
  EXPECT_EQ(m.factories[0].counts[0], std::llround(0.5e-3 / m.shapes[0].mass));
  EXPECT_EQ(m.factories[0].counts[1], std::llround(0.5e-3 / m.shapes[1].mass));
  EXPECT_THROW(compile(base() + factory("[{ shape = \"ball\", mass_fraction = 0.5 }]", "\"once\"", "total_mass = 1e-3\n")),
               core::InputError);  // fractions must add up to 1
  EXPECT_THROW(compile(base() + factory("[{ shape = \"ball\", count = 5 }, { shape = \"c5\", mass_fraction = 1.0 }]", "\"once\"")),
               core::InputError);  // one kind per mix
}

TEST(Factories, RateFactoryInsertsOnScheduleWithSeededOrientations) {
  auto run = [&](unsigned seed) {
    std::string text = base() + factory("[{ shape = \"c5\", count = 400 }]", "2000.0", "",
                                        "{ type = \"cylinder\", base = [0.025, 0.008, 0.004], radius = 0.006, height = 0.01 }");
    text.replace(text.find("duration = 1.0"), 14, "duration = 1.0\nseed = " + std::to_string(seed));
    const auto m = compile(text);
    dem::State s = dem::initial_state(m);
    dem::RunOptions o;
    o.duration = 0.05;
    dem::run(m, s, o);
    return s;
  };
  const auto a = run(7), b = run(7), c = run(8);
  EXPECT_NEAR(double(a.n_bodies()), 2000 * 0.05, 3);  // on schedule, batches of 2 every 1 ms (region drained by gravity)
  ASSERT_EQ(a.n_bodies(), b.n_bodies());
  EXPECT_EQ(a.orientation[5].coeffs(), b.orientation[5].coeffs());
  EXPECT_NE(a.orientation[5].coeffs(), c.orientation[5].coeffs());
}

TEST(Factories, ARateBeyondWhatAnInt64CountsInsertsEverythingAtOnce) {
  // 1e300 bodies per second: every body is due at the first insertion, as with "once"
  const auto m = compile(base() + factory("[{ shape = \"ball\", count = 200 }]", "1e300"));
  dem::State s = dem::initial_state(m);
  dem::run_factories(m, s);
  EXPECT_EQ(s.n_bodies(), 200u);
  EXPECT_TRUE(dem::factories_finished(s));
}

TEST(Factories, OnceFactoryThatCannotPlaceItsBodiesSaysSo) {
  const auto m = compile(base() + factory("[{ shape = \"ball\", count = 200000 }]", "\"once\"", "max_attempts = 50\n"));
  dem::State s = dem::initial_state(m);
  try {
    dem::run_factories(m, s);
    FAIL();
  } catch (const core::RunError& e) {
    EXPECT_NE(std::string(e.what()).find("placed only"), std::string::npos) << e.what();
  }
}

TEST(Factories, BlockedRateFactoryGivesUpWithAReason) {
  // no gravity and no outflow: the region fills and stays full
  std::string text = base(0.0) + factory("[{ shape = \"ball\", count = 100000 }]", "1e5",
                                         "give_up_after = 0.01\nmax_attempts = 20\n",
                                         "{ type = \"box\", min = [0.01, 0.005, 0.01], max = [0.013, 0.008, 0.013] }");
  text.replace(text.find("velocity = [0.0, 0.0, -0.5]"), 27, "velocity = [0.0, 0.0, 0.0]");
  const std::string e = run_error(compile(text), 0.5);
  EXPECT_NE(e.find("could not place a body"), std::string::npos) << e;
}

TEST(Factories, SettledStopEndsThePourEarly) {
  std::string text = base() + factory("[{ shape = \"ball\", count = 100 }]", "\"once\"", "",
                                      "{ type = \"box\", min = [0.001, 0.001, 0.001], max = [0.049, 0.015, 0.004] }") +
                     "[stop]\nsettled = { kinetic_energy_per_body = 1e-10, for = 0.005 }\n";
  const auto m = compile(text);
  dem::State s = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = 0.5;
  const auto r = dem::run(m, s, o);
  EXPECT_EQ(r.stop_reason, "settled");
  EXPECT_LT(s.time, 0.45);
  EXPECT_LT(dem::kinetic_energy(m, s) / double(s.n_alive()), 1e-10);
  EXPECT_EQ(s.n_alive(), 100u);
}

// A bed poured at the floor and one ball dropped from 45 mm: the mean energy per body falls
// below the threshold while that ball is still in the air (its own energy shared among 101
// bodies), so the energy alone stops the run with a body falling; with max_speed the run
// goes on until it has landed and every body is slow.
TEST(Factories, SettledStopWithMaxSpeedWaitsForTheLastBodyToLand) {
  const std::string pour = base() +
                           factory("[{ shape = \"ball\", count = 100 }]", "\"once\"", "",
                                   "{ type = \"box\", min = [0.001, 0.001, 0.001], max = [0.049, 0.015, 0.004] }") +
                           factory("[{ shape = \"ball\", count = 1 }]", "\"once\"", "",
                                   "{ type = \"box\", min = [0.024, 0.007, 0.044], max = [0.026, 0.009, 0.046] }");
  dem::RunOptions o;
  o.duration = 0.5;
  const auto energy_only = compile(pour + "[stop]\nsettled = { kinetic_energy_per_body = 1e-8, for = 0.005 }\n");
  dem::State a = dem::initial_state(energy_only);
  EXPECT_EQ(dem::run(energy_only, a, o).stop_reason, "settled");
  EXPECT_GT(dem::max_body_speed(a), 0.3) << "stopped at t = " << a.time << " s";

  const auto with_speed = compile(pour + "[stop]\nsettled = { kinetic_energy_per_body = 1e-8, for = 0.005, max_speed = 0.01 }\n");
  dem::State b = dem::initial_state(with_speed);
  EXPECT_EQ(dem::run(with_speed, b, o).stop_reason, "settled");
  EXPECT_LT(dem::max_body_speed(b), 0.01);
  EXPECT_GT(b.time, a.time);
  EXPECT_LT(b.time, 0.45);
  EXPECT_EQ(b.n_alive(), 101u);

  EXPECT_THROW(compile(pour + "[stop]\nsettled = { kinetic_energy_per_body = 1e-8, max_speed = 0 }\n"), core::InputError);
}
