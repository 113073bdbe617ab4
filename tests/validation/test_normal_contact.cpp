// Chung & Ooi (2011) tests 1-3 and energy conservation (validation.md).
#include <cmath>
#include <gtest/gtest.h>

#include "support/dem_cases.hpp"

using namespace dem_cases;

namespace {

struct ImpactResult {
  double max_overlap = 0, max_force = 0, contact_time = 0;
  dem::Vec3 v_after, w_after;
  dem::State after;
};

// Runs until the bodies have met and separated; body 0 is tracked. `gap` is the overlap of
// body 0 with its partner (the other body or the wall).
template <class Gap>
ImpactResult impact(const dem::Model& m, Gap gap) {
  dem::State s = dem::initial_state(m);
  dem::compute_forces(m, s);
  ImpactResult r;
  bool met = false;
  for (int k = 0; k < 2000000; ++k) {
    dem::step(m, s);
    const double g = gap(s);
    if (g > 0) {
      met = true;
      r.contact_time += m.time_step;
      r.max_overlap = std::max(r.max_overlap, g);
      r.max_force = std::max(r.max_force, s.force[0].norm());
    } else if (met) {
      break;
    }
  }
  r.v_after = s.velocity[0];
  r.w_after = s.angular_velocity[0];
  r.after = s;
  return r;
}

double e_star_of(double e1, double n1, double e2, double n2) {
  return 1.0 / ((1 - n1 * n1) / e1 + (std::isinf(e2) ? 0.0 : (1 - n2 * n2) / e2));
}

struct Analytic {
  double overlap, force, time;
};
Analytic hertz(double m_star, double r_star, double e_star, double v) {
  Analytic a;
  a.overlap = std::pow(15 * m_star * v * v / (16 * e_star * std::sqrt(r_star)), 0.4);
  a.force = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(a.overlap, 1.5);
  a.time = 2.87 * std::pow(m_star * m_star / (r_star * e_star * e_star * v), 0.2);
  return a;
}

struct Test1Case {
  const char* name;
  double youngs, poisson, density, overlap_um, force_kn, time_us;
};

}  // namespace

class ChungOoiTest1 : public ::testing::TestWithParam<Test1Case> {};

// Two identical spheres, R = 10 mm, head-on at ±10 m/s, elastic (e = 1).
TEST_P(ChungOoiTest1, TwoSpheresHeadOn) {
  const auto c = GetParam();
  const double R = 0.01, v = 10.0;
  const double mass = c.density * 4.0 / 3.0 * M_PI * R * R * R;
  const Analytic a = hertz(mass / 2, R / 2, e_star_of(c.youngs, c.poisson, c.youngs, c.poisson), 2 * v);
  const double dt = a.time / 2000;
  const auto m = compile(simulation(dt) + material("M", c.density, c.youngs, c.poisson) + interaction("M", "M", 1.0, 0.0) +
                         sphere_shape("ball", "M", R) + particle("ball", -R - 1e-6, 0, 0, v) +
                         particle("ball", R + 1e-6, 0, 0, -v));
  const auto r = impact(m, [&](const dem::State& s) { return 2 * R - (s.position[1] - s.position[0]).norm(); });
  // against the closed forms ...
  EXPECT_NEAR(r.max_overlap, a.overlap, 0.01 * a.overlap);
  EXPECT_NEAR(r.max_force, a.force, 0.01 * a.force);
  EXPECT_NEAR(r.contact_time, a.time, 0.01 * a.time);
  // ... and the benchmark's printed figures
  EXPECT_NEAR(r.max_overlap * 1e6, c.overlap_um, 0.01 * c.overlap_um);
  EXPECT_NEAR(r.max_force / 1e3, c.force_kn, 0.01 * c.force_kn);
  EXPECT_NEAR(r.contact_time * 1e6, c.time_us, 0.01 * c.time_us);
  // elastic: the speed comes back whole
  EXPECT_NEAR(r.v_after.x(), -v, 1e-4 * v);
}

INSTANTIATE_TEST_SUITE_P(Materials, ChungOoiTest1,
                         ::testing::Values(Test1Case{"glass", 48e9, 0.20, 2800, 274, 10.70, 40.3},
                                           Test1Case{"limestone", 20e9, 0.25, 2500, 368, 7.11, 54.2}),
                         [](const auto& info) { return std::string(info.param.name); });

class ChungOoiTest2 : public ::testing::TestWithParam<Test1Case> {};

// A sphere of R = 0.1 m onto a rigid flat wall at 0.2 m/s, elastic.
TEST_P(ChungOoiTest2, SphereOntoRigidWall) {
  const auto c = GetParam();
  const double R = 0.1, v = 0.2;
  const double mass = c.density * 4.0 / 3.0 * M_PI * R * R * R;
  const Analytic a = hertz(mass, R, e_star_of(c.youngs, c.poisson, INFINITY, 0.3), v);
  const auto m = compile(simulation(a.time / 2000) + material("M", c.density, c.youngs, c.poisson) +
                         material("rigid", 1000, INFINITY, 0.3) + interaction("M", "M", 1.0, 0.0) +
                         interaction("M", "rigid", 1.0, 0.0) + sphere_shape("ball", "M", R) + plane(0, 0, 1, "rigid") +
                         particle("ball", 0, 0, R + 1e-7, 0, 0, -v));
  const auto r = impact(m, [&](const dem::State& s) { return R - s.position[0].z(); });
  EXPECT_NEAR(r.max_overlap * 1e6, c.overlap_um, 0.01 * c.overlap_um);
  EXPECT_NEAR(r.max_force / 1e3, c.force_kn, 0.01 * c.force_kn);
  EXPECT_NEAR(r.contact_time * 1e6, c.time_us, 0.01 * c.time_us);
  EXPECT_NEAR(r.max_overlap, a.overlap, 0.01 * a.overlap);
}

INSTANTIATE_TEST_SUITE_P(Materials, ChungOoiTest2,
                         ::testing::Values(Test1Case{"Al_alloy", 70e9, 0.30, 2699, 49.7, 11.37, 732},
                                           Test1Case{"Mg_alloy", 40e9, 0.35, 1800, 52.1, 7.23, 767}),
                         [](const auto& info) { return std::string(info.param.name); });

struct Test3Case {
  const char* name;
  double youngs, poisson, density;
};

class ChungOoiTest3 : public ::testing::TestWithParam<Test3Case> {};

// A sphere of R = 2.5 mm onto a rigid wall at 3.9 m/s: output restitution = input, e = 0.2..1.
TEST_P(ChungOoiTest3, RestitutionOutEqualsIn) {
  const auto c = GetParam();
  const double R = 2.5e-3, v = 3.9;
  const double mass = c.density * 4.0 / 3.0 * M_PI * R * R * R;
  const Analytic a = hertz(mass, R, e_star_of(c.youngs, c.poisson, INFINITY, 0.3), v);
  for (double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
    const auto m = compile(simulation(a.time / 1000) + material("M", c.density, c.youngs, c.poisson) +
                           material("rigid", 1000, INFINITY, 0.3) + interaction("M", "M", e, 0.0) +
                           interaction("M", "rigid", e, 0.0) + sphere_shape("ball", "M", R) + plane(0, 0, 1, "rigid") +
                           particle("ball", 0, 0, R + 1e-8, 0, 0, -v));
    const auto r = impact(m, [&](const dem::State& s) { return R - s.position[0].z(); });
    EXPECT_NEAR(r.v_after.z() / v, e, 0.01 * e) << "input e = " << e;
  }
}

INSTANTIATE_TEST_SUITE_P(Materials, ChungOoiTest3,
                         ::testing::Values(Test3Case{"alumina", 380e9, 0.23, 4000}, Test3Case{"cast_iron", 100e9, 0.25, 7000}),
                         [](const auto& info) { return std::string(info.param.name); });

// Elastic (e = 1, μ = 0) collision of two unequal spheres, off-centre: kinetic energy and
// momentum are conserved.
TEST(Energy, ElasticTwoSphereCollisionConservesKineticEnergy) {
  const double r1 = 1e-3, r2 = 0.6e-3, v = 1.0;
  const auto m = compile(simulation(2e-8) + material("M", 2500, 1e9, 0.25) + interaction("M", "M", 1.0, 0.0) +
                         sphere_shape("big", "M", r1) + sphere_shape("small", "M", r2) +
                         particle("big", 0, 0, 0, v, 0, 0) + particle("small", r1 + r2 + 1e-6, 0.4e-3, 0, -v, 0, 0));
  dem::State s = dem::initial_state(m);
  const double e0 = dem::kinetic_energy(m, s);
  const dem::Vec3 p0 = m.shapes[0].mass * s.velocity[0] + m.shapes[1].mass * s.velocity[1];
  const auto r = impact(m, [&](const dem::State& st) { return r1 + r2 - (st.position[1] - st.position[0]).norm(); });
  EXPECT_GT(r.max_overlap, 0);
  const dem::State& after = r.after;
  const double e1 = dem::kinetic_energy(m, after);
  const dem::Vec3 p1 = m.shapes[0].mass * after.velocity[0] + m.shapes[1].mass * after.velocity[1];
  EXPECT_NEAR(e1, e0, 1e-6 * e0);
  EXPECT_NEAR((p1 - p0).norm(), 0.0, 1e-9 * p0.norm() + 1e-15);
  EXPECT_GT(std::abs(after.velocity[1].y()), 0.01);  // it really was an oblique hit
}
