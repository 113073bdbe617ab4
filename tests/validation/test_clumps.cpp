// Clumps: union mass properties against exact integrals, torque-free rotation (and the step's
// rotor against the scalar one, to the bit), coming to rest.
#include <cmath>
#include <gtest/gtest.h>

#include "dem/free_rotor.hpp"
#include "geometry/clump_fit.hpp"
#include "geometry/clump_mass.hpp"
#include "support/dem_cases.hpp"
#include "support/bits.hpp"

using namespace dem_cases;
using geometry::Sphere;

namespace {

using test_bits::same_bits;

// Exact mass properties (unit density) of coaxial spheres on the x axis: the union's cross
// section at x is the largest of the discs there, so volume and inertia are 1-D integrals
// (Simpson's rule, 200k intervals: exact to ~1e-12 relative).
struct Coaxial {
  double volume = 0, com = 0, ixx = 0, iyy = 0;
};
Coaxial coaxial_union(const std::vector<std::pair<double, double>>& spheres) {  // (x, r)
  double lo = 1e300, hi = -1e300;
  for (auto [x, r] : spheres) lo = std::min(lo, x - r), hi = std::max(hi, x + r);
  const int n = 200000;
  const double h = (hi - lo) / n;
  auto area_r2 = [&](double x) {
    double a2 = 0;
    for (auto [c, r] : spheres) a2 = std::max(a2, r * r - (x - c) * (x - c));
    return a2;
  };
  double v = 0, mx = 0, mxx = 0, ixx = 0, idisc = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = lo + i * h, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double a2 = area_r2(x);
    v += w * M_PI * a2;
    mx += w * M_PI * a2 * x;
    mxx += w * M_PI * a2 * x * x;
    ixx += w * M_PI / 2 * a2 * a2;
    idisc += w * M_PI / 4 * a2 * a2;
  }
  Coaxial c;
  c.volume = v * h / 3;
  c.com = mx * h / 3 / c.volume;
  c.ixx = ixx * h / 3;
  c.iyy = idisc * h / 3 + mxx * h / 3 - c.volume * c.com * c.com;
  return c;
}

}  // namespace

TEST(ClumpMass, TwoEqualOverlappingSpheresMatchClosedForm) {
  const double r = 1e-3, d = 1.2e-3;
  const auto p = geometry::union_mass_properties({{{-d / 2, 0, 0}, r}, {{d / 2, 0, 0}, r}});
  // closed form: two spheres less the lens they share
  const double lens = M_PI * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  const double volume = 2 * 4.0 / 3.0 * M_PI * r * r * r - lens;
  EXPECT_NEAR(p.volume, volume, 0.005 * volume);
  EXPECT_NEAR(p.centre_of_mass.norm(), 0.0, 0.01 * r);
  const auto exact = coaxial_union({{-d / 2, r}, {d / 2, r}});
  EXPECT_NEAR(exact.volume, volume, 1e-9 * volume);  // the integral agrees with the closed form
  // ascending principal moments: the symmetry axis (x) has the smallest
  EXPECT_NEAR(p.principal_inertia[0], exact.ixx, 0.005 * exact.ixx);
  EXPECT_NEAR(p.principal_inertia[1], exact.iyy, 0.005 * exact.iyy);
  EXPECT_NEAR(p.principal_inertia[2], exact.iyy, 0.005 * exact.iyy);
  EXPECT_NEAR(std::abs(p.axes.col(0).x()), 1.0, 1e-6);
  // and a plain sum of sphere volumes would have been far off
  EXPECT_GT(2 * 4.0 / 3.0 * M_PI * r * r * r / volume, 1.1);
}

TEST(ClumpMass, UnequalChainAndFrame) {
  const std::vector<std::pair<double, double>> chain = {{0, 4e-4}, {5e-4, 3e-4}, {-4.5e-4, 2.5e-4}};
  const auto exact = coaxial_union(chain);
  std::vector<Sphere> spheres;
  for (auto [x, r] : chain) spheres.push_back({{x, 0.2e-3, -0.1e-3}, r});
  const auto p = geometry::union_mass_properties(spheres);
  EXPECT_NEAR(p.volume, exact.volume, 0.005 * exact.volume);
  EXPECT_NEAR(p.centre_of_mass.x(), exact.com, 2e-6);
  EXPECT_NEAR(p.centre_of_mass.y(), 0.2e-3, 2e-6);
  EXPECT_NEAR(p.principal_inertia[0], exact.ixx, 0.005 * exact.ixx);
  // re-centred: the principal-frame spheres have their centre of mass at the origin
  const auto q = geometry::union_mass_properties(geometry::to_principal_frame(spheres, p));
  EXPECT_LT(q.centre_of_mass.norm(), 2e-6);
  EXPECT_NEAR(q.principal_inertia[2], p.principal_inertia[2], 0.005 * p.principal_inertia[2]);
}

namespace {
const char* kClump5 =
    "[[shape]]\nname = \"c5\"\nmaterial = \"M\"\nspheres = [[0.0, 0.0, 0.0, 4.0e-4], [4.0e-4, 0.0, 0.0, 3.0e-4], "
    "[-4.5e-4, 0.0, 0.0, 2.8e-4], [0.0, 3.5e-4, 0.0, 3.0e-4], [0.0, -2.0e-4, 2.5e-4, 2.6e-4]]\n";
}

// An asymmetric clump spinning freely near its unstable intermediate axis tumbles, but its
// angular momentum stays exactly fixed and its energy bounded (symplectic splitting).
TEST(ClumpDynamics, TorqueFreeRotationConservesMomentumAndEnergy) {
  const auto m = compile(simulation(1e-5) + material("M", 1000, 25e6, 0.25) + interaction("M", "M", 0.5, 0.5) + kClump5 +
                         "[[particle]]\nshape = \"c5\"\nposition = [0.0, 0.0, 0.0]\nangular_velocity = [0.3, 30.0, 0.2]\n");
  dem::State s = dem::initial_state(m);
  const auto& sh = m.shapes[0];
  ASSERT_GT(sh.inertia[2] - sh.inertia[0], 0.2 * sh.inertia[2]);  // really asymmetric
  dem::compute_forces(m, s);
  const dem::Vec3 l0 = s.angular_momentum[0];
  const double e0 = dem::kinetic_energy(m, s);
  double worst_e = 0;
  dem::Vec3 axis0 = s.orientation[0] * dem::Vec3::UnitY();
  double min_dot = 1;
  for (int k = 0; k < 100000; ++k) {
    dem::step(m, s);
    worst_e = std::max(worst_e, std::abs(dem::kinetic_energy(m, s) - e0) / e0);
    min_dot = std::min(min_dot, axis0.dot(s.orientation[0] * dem::Vec3::UnitY()));
  }
  EXPECT_LT((s.angular_momentum[0] - l0).norm(), 1e-12 * l0.norm());
  EXPECT_LT(worst_e, 1e-4);
  EXPECT_LT(min_dot, 0.0) << "the body should have tumbled (Dzhanibekov effect)";
  EXPECT_LT(s.position[0].norm(), 1e-15);
}

// One step of an isolated, torque-free five-sphere clump turns it as free_rotor does, to the
// bit, whether its spin is slow (the lanes) or fast enough to leave the series (free_rotor).
TEST(ClumpDynamics, TheStepTurnsATorqueFreeClumpAsTheScalarRotor) {
  for (const char* spin : {"[0.3, 30.0, 0.2]", "[300.0, 30000.0, 200.0]"}) {
    const auto m = compile(simulation(1e-6) + material("M", 1000, 25e6, 0.25) + interaction("M", "M", 0.5, 0.5) + kClump5 +
                           "[[particle]]\nshape = \"c5\"\nposition = [0.0, 0.0, 0.0]\norientation = [0.8, 0.3, 0.4, 0.1]\n"
                           "angular_velocity = " + std::string(spin) + "\n");
    dem::State s = dem::initial_state(m);
    dem::compute_forces(m, s);
    ASSERT_EQ(s.torque[0].norm(), 0.0);
    dem::Quat want = s.orientation[0];
    dem::free_rotor(m.shapes[0].inv_inertia, s.angular_momentum[0], want, m.time_step);
    dem::step(m, s);
    const dem::Quat& got = s.orientation[0];
    EXPECT_TRUE(same_bits(got.w(), want.w()) && same_bits(got.x(), want.x()) && same_bits(got.y(), want.y()) &&
                same_bits(got.z(), want.z()))
        << "spin " << spin;
  }
}

// A clump dropped onto a plane bounces, rocks and comes to rest on it.
TEST(ClumpDynamics, ClumpRestingOnAPlaneComesToRest) {
  const auto m = compile(simulation(4e-6, 0, 0, -9.81) + material("M", 1000, 10e6, 0.25) +
                         material("wall", 1190, 100e6, 0.25) + interaction("M", "M", 0.3, 0.5) +
                         interaction("M", "wall", 0.3, 0.5, 0.01, "cdt") + kClump5 + plane(0, 0, 1, "wall") +
                         "[[particle]]\nshape = \"c5\"\nposition = [0.0, 0.0, 0.003]\norientation = [0.8, 0.3, 0.4, 0.1]\n"
                         "angular_velocity = [5.0, -3.0, 2.0]\n");
  dem::State s = dem::initial_state(m);
  dem::compute_forces(m, s);
  const double drop_energy = m.shapes[0].mass * 9.81 * 0.003;
  while (s.time < 0.6) dem::step(m, s);
  EXPECT_LT(dem::kinetic_energy(m, s), 1e-8 * drop_energy);
  // resting: every sphere above the plane by at most its radius, the lowest touching it
  double lowest = 1;
  for (std::size_t i = 0; i < s.n_spheres(); ++i) lowest = std::min(lowest, s.sphere_position[i].z() - s.sphere_radius[i]);
  EXPECT_LT(lowest, 0.0);
  EXPECT_GT(lowest, -0.01e-3);
  EXPECT_NEAR(s.force[0].z(), m.shapes[0].mass * 9.81, 1e-3 * m.shapes[0].mass * 9.81);
}

// `segheap shape fit`: the union has the target volume-equivalent diameter, its centre of
// mass at the origin and its principal axes on the frame's, whatever the kind and count.
TEST(ClumpFit, UnionHasTheTargetVolumeEquivalentDiameterInItsPrincipalFrame) {
  for (auto kind : {geometry::ClumpKind::Elongated, geometry::ClumpKind::Lumpy})
    for (int n : {1, 3, 5, 8, 10}) {
      geometry::ClumpFitSpec s;
      s.kind = kind;
      s.spheres = n;
      s.d_eq = 938e-6;
      const auto spheres = geometry::fit_clump(s);
      ASSERT_EQ(int(spheres.size()), n);
      const auto p = geometry::union_mass_properties(spheres);
      EXPECT_NEAR(std::cbrt(6 * p.volume / M_PI), 938e-6, 938e-6 * 0.002) << geometry::to_string(kind) << " " << n;
      EXPECT_LT(p.centre_of_mass.norm(), 5e-6);
      // elongated granules are longer than wide
      if (kind == geometry::ClumpKind::Elongated && n >= 3) EXPECT_GT(p.extents.maxCoeff() / p.extents.minCoeff(), 1.3);
    }
  // a sphere's surface is 4πr²; sphericity of the union below 1 for a clump
  const std::vector<geometry::Sphere> one = {{Eigen::Vector3d::Zero(), 1e-3}};
  EXPECT_NEAR(geometry::union_surface_area(one), 4 * M_PI * 1e-6, 1e-9);
}

TEST(ClumpMass, ManySmallSpreadOutSpheresIntegrateFastAndStillExactly) {
  // a chain of 1,000 spheres of 0.1 mm radius, 160 mm long: the grid of cells x spheres
  // (64 million x 1,000) took minutes, and a grid of 400 along the longest side would have
  // cells larger than the spheres. Exact volume: the spheres less the lens each neighbour
  // pair at distance d shares, pi (4r + d)(2r - d)^2 / 12.
  std::vector<geometry::Sphere> spheres;
  const double r = 1e-4, d = 1.6e-4;
  for (int i = 0; i < 1000; ++i) spheres.push_back({{i * d, 0.0, 0.0}, r});
  const auto p = geometry::union_mass_properties(spheres);
  const double lens = M_PI * (4 * r + d) * std::pow(2 * r - d, 2) / 12;
  const double exact = 1000 * 4.0 / 3.0 * M_PI * r * r * r - 999 * lens;
  EXPECT_NEAR(p.volume / exact, 1, 0.02);
  EXPECT_NEAR(p.centre_of_mass.x(), 999 * d / 2, 0.01 * d);
  EXPECT_EQ(geometry::connected_pieces(spheres), 1u);
}
