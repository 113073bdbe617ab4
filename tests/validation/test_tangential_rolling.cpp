// Tangential contact (oblique impact) and rolling friction against analytic answers.
#include <cmath>
#include <gtest/gtest.h>

#include "support/dem_cases.hpp"

using namespace dem_cases;

namespace {
constexpr double kG = 9.81;
}

// A sphere hits a wall obliquely, fast enough along the wall that it slides throughout.
// Rigid-body impact theory with Coulomb friction: J_n = m (1 + e) v_n, J_t = μ J_n, so
//   v_t' = v_t − μ (1 + e) v_n,   ω' = J_t R / I = 5 μ (1 + e) v_n / (2 R),
// valid while v_t > 7/2 μ (1 + e) v_n (slip never stops). Here v_n = 0.5, v_t = 0.866 m/s,
// μ = 0.1, e = 0.5: v_t' = 0.791 m/s, ω' = 37.5/R... (see below).
TEST(Tangential, ObliqueSlidingImpactMatchesRigidBodyTheory) {
  const double R = 1e-3, vn = 0.5, vt = 0.8660254037844386, mu = 0.1;
  for (double e : {0.5, 0.9}) {
    const auto m = compile(simulation(1e-8) + material("M", 2500, 5e9, 0.25) + material("rigid", 1000, INFINITY, 0.25) +
                           interaction("M", "M", e, mu) + interaction("M", "rigid", e, mu) + sphere_shape("ball", "M", R) +
                           plane(0, 0, 1, "rigid") + particle("ball", 0, 0, R + 1e-9, vt, 0, -vn));
    dem::State s = dem::initial_state(m);
    dem::compute_forces(m, s);
    bool met = false;
    for (int k = 0; k < 1000000; ++k) {
      dem::step(m, s);
      if (s.position[0].z() < R) met = true;
      else if (met) break;
    }
    ASSERT_TRUE(met);
    const double jn = 1 + e;  // per unit mass and v_n
    EXPECT_NEAR(s.velocity[0].z(), e * vn, 0.01 * e * vn) << "e = " << e;
    EXPECT_NEAR(s.velocity[0].x(), vt - mu * jn * vn, 0.01 * (mu * jn * vn)) << "e = " << e;
    // rolling forward about -y for motion along +x with the wall below: ω_y > 0
    const double w_expected = 5 * mu * jn * vn / (2 * R);
    EXPECT_NEAR(s.angular_velocity[0].y(), w_expected, 0.01 * w_expected) << "e = " << e;
    EXPECT_NEAR(s.angular_velocity[0].x(), 0.0, 1e-9);
  }
}

// A sphere rolling without slip on a plane under `cdt` rolling friction. The resistance
// torque is M = μ_r R F_n = μ_r R m g; with the rolling constraint a = α R the equations
//   m a = −F_f,  I α = F_f R − M   give   a = −M / (R (m + I/R²)) = −5/7 μ_r g,
// so it stops after t = 7 v0 / (5 μ_r g) having rolled s = 7 v0² / (10 μ_r g).
TEST(Rolling, CdtSphereRollsToAStopWhereTheAnalyticSolutionSays) {
  const double R = 1e-3, v0 = 0.1, mu_r = 0.05, rho = 1000, youngs = 25e6, nu = 0.25;
  const double mass = rho * 4.0 / 3.0 * M_PI * R * R * R;
  const double e_star = 1.0 / ((1 - nu * nu) / youngs);
  const double overlap = std::pow(3 * mass * kG / (4 * e_star * std::sqrt(R)), 2.0 / 3.0);  // at rest
  const auto m = compile(simulation(2e-6, 0, 0, -kG) + material("M", rho, youngs, nu) +
                         material("rigid", 1000, INFINITY, 0.25) + interaction("M", "M", 0.5, 0.5, mu_r, "cdt") +
                         interaction("M", "rigid", 0.5, 0.5, mu_r, "cdt") + sphere_shape("ball", "M", R) +
                         plane(0, 0, 1, "rigid") + particle("ball", 0, 0, R - overlap, v0, 0, 0, 0, v0 / R, 0));
  dem::State s = dem::initial_state(m);
  dem::compute_forces(m, s);
  const double t_stop = 7 * v0 / (5 * mu_r * kG), s_stop = 7 * v0 * v0 / (10 * mu_r * kG);
  double stopped_at = -1;
  while (s.time < 1.5 * t_stop) {
    dem::step(m, s);
    if (stopped_at < 0 && s.velocity[0].x() < 1e-4 * v0) stopped_at = s.time;
  }
  EXPECT_NEAR(s.position[0].x(), s_stop, 0.02 * s_stop);
  EXPECT_NEAR(stopped_at, t_stop, 0.02 * t_stop);
  EXPECT_LT(std::abs(s.velocity[0].x()), 1e-4 * v0);     // and it stays stopped
  EXPECT_LT(std::abs(s.angular_velocity[0].y()), 0.05);  // rad/s
}

// `epsd` holds a sphere on an incline while tan θ < μ_r: the gravity torque about the
// contact, m g R sin θ, is below the largest spring torque μ_r R m g cos θ. Steeper than
// that it rolls away with a = 5/7 g (sin θ − μ_r cos θ) (resistance at its limit).
// The incline is modelled by tilting gravity over a horizontal plane.
TEST(Rolling, EpsdHoldsBelowTheCriticalSlopeAndRollsAboveIt) {
  const double R = 1e-3, mu_r = 0.1, rho = 1000, youngs = 25e6, nu = 0.25;
  const double mass = rho * 4.0 / 3.0 * M_PI * R * R * R;
  const double e_star = 1.0 / ((1 - nu * nu) / youngs);
  auto run = [&](double theta_deg, double duration) {
    const double th = theta_deg * M_PI / 180;
    const double overlap = std::pow(3 * mass * kG * std::cos(th) / (4 * e_star * std::sqrt(R)), 2.0 / 3.0);
    const auto m = compile(simulation(2e-6, kG * std::sin(th), 0, -kG * std::cos(th)) + material("M", rho, youngs, nu) +
                           material("rigid", 1000, INFINITY, 0.25) + interaction("M", "M", 0.5, 0.8, mu_r, "epsd") +
                           interaction("M", "rigid", 0.5, 0.8, mu_r, "epsd") + sphere_shape("ball", "M", R) +
                           plane(0, 0, 1, "rigid") + particle("ball", 0, 0, R - overlap));
    dem::State s = dem::initial_state(m);
    dem::compute_forces(m, s);
    while (s.time < duration) dem::step(m, s);
    return s.position[0].x();
  };
  // critical angle atan(0.1) = 5.71°
  EXPECT_LT(std::abs(run(3.0, 0.2)), 0.01 * R) << "should stay at rest";
  EXPECT_LT(std::abs(run(5.0, 0.2)), 0.05 * R) << "should stay at rest";
  const double th = 10 * M_PI / 180, t = 0.2;
  const double expected = 0.5 * 5.0 / 7.0 * kG * (std::sin(th) - mu_r * std::cos(th)) * t * t;
  EXPECT_NEAR(run(10.0, t), expected, 0.05 * expected) << "should roll away";
}
