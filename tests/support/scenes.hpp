// Snapshots built directly (no DEM run) for renderer and layer tests.
#pragma once
#include <array>
#include <random>

#include "snapshot/snapshot.hpp"

namespace scenes {

// Two species A (blue) and B (beige) of single spheres; a box when box_mm is given.
inline snapshot::Snapshot two_species(double radius_a, double radius_b, std::array<double, 3> box_mm = {0, 0, 0}) {
  snapshot::Snapshot s;
  s.materials = {{"A", 1000, true, {40, 90, 200}}, {"B", 1200, true, {230, 220, 190}}, {"wall", 1190, false, {}}};
  for (int k = 0; k < 2; ++k) {
    snapshot::ShapeInfo sh;
    sh.name = k ? "ball-B" : "ball-A";
    sh.material = k;
    const double r = k ? radius_b : radius_a;
    sh.mass = s.materials[k].density * 4.0 / 3.0 * M_PI * r * r * r;
    sh.spheres = {{0, 0, 0, r}};
    s.shapes.push_back(sh);
  }
  if (box_mm[0] > 0) {
    s.has_container = true;
    s.container_max = {box_mm[0] / 1000, box_mm[1] / 1000, box_mm[2] / 1000};
  }
  return s;
}

inline void add(snapshot::Snapshot& s, std::uint32_t shape, double x, double y, double z) {
  snapshot::BodyInfo b;
  b.id = static_cast<std::int64_t>(s.bodies.size()) + 1;
  b.shape = shape;
  b.position = {x, y, z};
  s.bodies.push_back(b);
}

// A heap-like pile: n spheres at random in a box (overlaps allowed), under a triangular
// surface peaking at the middle. Seeded.
inline snapshot::Snapshot random_pile(int n, unsigned seed, double w_mm = 60, double d_mm = 16, double h_mm = 40) {
  auto s = two_species(0.5e-3, 0.55e-3, {w_mm, d_mm, h_mm});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  while (static_cast<int>(s.bodies.size()) < n) {
    const double x = u(rng) * w_mm, y = 0.5 + u(rng) * (d_mm - 1), z = 0.5 + u(rng) * (h_mm * 0.75);
    const double top = h_mm * 0.75 * (1 - std::fabs(x - w_mm / 2) / (w_mm / 2)) + 1;
    if (z > top) continue;
    add(s, u(rng) < 0.5 ? 0 : 1, x / 1000, y / 1000, z / 1000);
  }
  return s;
}

}  // namespace scenes
