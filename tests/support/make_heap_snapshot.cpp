// Writes a snapshot shaped like the paper's heap for the render benchmark: N clumps (5- and
// 8-sphere, ~1 mm) packed on a jittered lattice under a 34° heap in the 191 x 16 x 200 mm
// box, randomly oriented. Usage: make_heap_snapshot OUT.snap [N=110000] [seed=1]
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "snapshot/snapshot.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_heap_snapshot OUT.snap [N] [seed]\n");
    return 2;
  }
  const long n = argc > 2 ? std::stol(argv[2]) : 110000;
  std::mt19937_64 rng(argc > 3 ? std::stoul(argv[3]) : 1);
  std::uniform_real_distribution<double> u(-1, 1);
  snapshot::Snapshot s;
  s.has_container = true;
  s.container_max = {0.191, 0.016, 0.200};
  s.materials = {{"TAED", 1000, true, {50, 105, 200}}, {"BP", 1000, true, {232, 222, 196}}};
  const int counts[2] = {5, 8};
  for (int k = 0; k < 2; ++k) {
    snapshot::ShapeInfo sh;
    sh.name = k ? "BP-8" : "TAED-5";
    sh.material = k;
    sh.mass = 1000 * M_PI / 6 * 1e-9;
    for (int i = 0; i < counts[k]; ++i) {
      const double a = 2 * M_PI * i / counts[k];
      sh.spheres.push_back({2.2e-4 * std::cos(a), 2.2e-4 * std::sin(a), (i % 2 ? 1.2e-4 : -1.2e-4), 3.0e-4});
    }
    s.shapes.push_back(sh);
  }
  // lattice spacing so that n clumps fill the heap: volume = 16 mm x half base x height
  const double tan_a = std::tan(34 * M_PI / 180), w = 0.191, d = 0.016;
  // heap cross-section area A(h) = h * 2 h / tan_a / 2 (clipped to the box width)
  double h = 0.02;
  auto area = [&](double hh) {
    const double half = std::min(w / 2, hh / tan_a);
    return 2 * (hh * half - tan_a * half * half / 2);
  };
  const double spacing = 0.85e-3;
  while (area(h) * d / (spacing * spacing * spacing) < n) h += 1e-4;
  long placed = 0;
  for (double z = spacing / 2; z < h && placed < n; z += spacing)
    for (double y = spacing / 2; y < d - spacing / 4 && placed < n; y += spacing)
      for (double x = spacing / 2; x < w && placed < n; x += spacing) {
        if (z > h - std::fabs(x - w / 2) * tan_a) continue;
        snapshot::BodyInfo b;
        b.id = placed + 1;
        b.shape = static_cast<std::uint32_t>(rng() % 2);
        b.position = {x + 0.1e-3 * u(rng), y + 0.1e-3 * u(rng), z + 0.1e-3 * u(rng)};
        const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
        b.orientation = {q.w(), q.x(), q.y(), q.z()};
        s.bodies.push_back(b);
        ++placed;
      }
  snapshot::write_snapshot(argv[1], s);
  std::size_t spheres = 0;
  for (const auto& b : s.bodies) spheres += s.shapes[b.shape].spheres.size();
  std::printf("%s: %ld clumps, %zu spheres, heap %.0f mm high\n", argv[1], placed, spheres, h * 1000);
  return 0;
}
