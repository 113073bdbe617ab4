#include "geometry/clump_fit.hpp"

#include <cmath>
#include <random>

#include "core/error.hpp"

namespace geometry {

namespace {
// evenly spread unit vectors (Fibonacci lattice on the sphere)
Eigen::Vector3d fibonacci(int i, int n) {
  const double golden = M_PI * (3 - std::sqrt(5.0));
  const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
  return {r * std::cos(golden * i), r * std::sin(golden * i), z};
}
}  // namespace

ClumpKind parse_clump_kind(const std::string& text) {
  if (text == "elongated") return ClumpKind::Elongated;
  if (text == "lumpy") return ClumpKind::Lumpy;
  throw core::InputError("--kind", "expected elongated or lumpy, got '" + text + "'");
}

const char* to_string(ClumpKind k) { return k == ClumpKind::Elongated ? "elongated" : "lumpy"; }

std::vector<Sphere> fit_clump(const ClumpFitSpec& s) {
  if (s.spheres < 1 || s.spheres > 64) throw core::InputError("--spheres", "must be 1..64");
  if (!(s.d_eq > 0)) throw core::InputError("--d-eq-um", "must be > 0");
  if (!(s.aspect >= 1 && s.aspect <= 5)) throw core::InputError("--aspect", "must be in [1, 5]");
  if (!(s.lumpiness > 0 && s.lumpiness < 1)) throw core::InputError("--lumpiness", "must be in (0, 1)");
  std::vector<Sphere> out;
  if (s.spheres == 1) return {{Eigen::Vector3d::Zero(), s.d_eq / 2}};
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double R = 1.0;  // built at unit size, scaled below
  if (s.kind == ClumpKind::Elongated) {
    const int n = s.spheres;
    const double half_len = s.aspect * R;  // the granule spans 2 aspect R along x, 2 R across
    for (int i = 0; i < n; ++i) {
      const double t = n == 1 ? 0 : -1 + 2.0 * i / (n - 1);
      const double r = R * (1 - 0.35 * t * t) * (1 + 0.04 * u(rng));
      const double x = t * (half_len - r);
      out.push_back({Eigen::Vector3d(x, 0.06 * R * u(rng), 0.06 * R * u(rng)), r});
    }
  } else {
    out.push_back({Eigen::Vector3d::Zero(), R});
    const int n = s.spheres - 1;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d d = fibonacci(i, n) + 0.25 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      d.normalize();
      const double r = R * (0.6 + 0.1 * u(rng));
      out.push_back({d * (s.lumpiness * R + 0.1 * R * u(rng)), r});
    }
  }
  const double target = M_PI / 6 * s.d_eq * s.d_eq * s.d_eq;
  for (int iter = 0; iter < 6; ++iter) {
    const auto p = union_mass_properties(out);
    const double f = std::cbrt(target / p.volume);
    if (std::fabs(f - 1) < 2e-4) break;
    for (auto& sp : out) sp.centre *= f, sp.radius *= f;
  }
  return to_principal_frame(out, union_mass_properties(out));
}

double union_surface_area(const std::vector<Sphere>& spheres, int samples) {
  double area = 0;
  for (std::size_t a = 0; a < spheres.size(); ++a) {
    int outside = 0;
    for (int i = 0; i < samples; ++i) {
      const Eigen::Vector3d p = spheres[a].centre + spheres[a].radius * fibonacci(i, samples);
      bool inside = false;
      for (std::size_t b = 0; b < spheres.size() && !inside; ++b)
        inside = b != a && (p - spheres[b].centre).norm() < spheres[b].radius;
      outside += !inside;
    }
    area += 4 * M_PI * spheres[a].radius * spheres[a].radius * outside / samples;
  }
  return area;
}

}  // namespace geometry
