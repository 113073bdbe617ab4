// segheap against LIGGGHTS on the same pour (label slow: ~5 minutes on 2 cores). The scenario
// tests/scenarios/crosscheck-pour.toml runs in segheap and, exported, in LIGGGHTS 3.8 on two
// MPI ranks; both settled heaps must agree in bed height, packing fraction and angle of
// repose within the tolerances below. Skips when liggghts is not installed.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "analysis/snapshot_bodies.hpp"
#include "snapshot/snapshot.hpp"
#include "support/paths.hpp"

namespace {

struct HeapFigures {
  double height_mm = 0, packing = 0, angle_deg = 0;
  int flanks = 0;
};

// Bed height and repose as `segheap repose` gives them. Packing fraction: the volume of the
// spheres whose centres lie in a probe box in the heap's core (16 mm wide about the peak, the
// full depth, from 1 mm above the floor to half the peak height) over the box's volume.
HeapFigures figures(const snapshot::Snapshot& s) {
  const auto sb = analysis::snapshot_bodies(s);
  const auto r = analysis::snapshot_repose(sb);
  HeapFigures f;
  f.height_mm = r.repose.peak_height_mm;
  for (const auto* flank : {&r.repose.left, &r.repose.right})
    if (*flank) f.angle_deg += (*flank)->angle_deg, ++f.flanks;
  if (f.flanks) f.angle_deg /= f.flanks;
  const double x0 = r.repose.peak_x_mm * 1e-3 - 0.008, x1 = x0 + 0.016;
  const double z0 = 0.001, z1 = 0.5 * f.height_mm * 1e-3;
  const double y0 = s.container_min[1], y1 = s.container_max[1];
  double volume = 0;
  for (const auto& b : s.bodies) {
    const auto& sh = s.shapes[b.shape];
    const Eigen::Quaterniond q(b.orientation[0], b.orientation[1], b.orientation[2], b.orientation[3]);
    for (const auto& sp : sh.spheres) {
      const Eigen::Vector3d c = q * Eigen::Vector3d(sp[0], sp[1], sp[2]) + Eigen::Vector3d(b.position[0], b.position[1], b.position[2]);
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1 && c.z() >= z0 && c.z() < z1)
        volume += 4.0 / 3.0 * M_PI * sp[3] * sp[3] * sp[3];
    }
  }
  f.packing = volume / ((x1 - x0) * (y1 - y0) * (z1 - z0));
  return f;
}

int run(const std::string& cmd) {
  std::printf("+ %s\n", cmd.c_str());
  std::fflush(stdout);
  return std::system(cmd.c_str());
}

}  // namespace

TEST(LiggghtsCrossCheck, SamePourSameHeap) {
  if (std::system("command -v liggghts >/dev/null && command -v mpirun >/dev/null") != 0)
    GTEST_SKIP() << "liggghts or mpirun not installed (apt-get install liggghts mpi-default-bin)";
  const auto work = testing_support::scratch("liggghts-crosscheck");
  const std::string segheap = SEGHEAP_BIN, scenario = std::string(SEGHEAP_SOURCE_DIR) + "/tests/scenarios/crosscheck-pour.toml";
  ASSERT_EQ(run(segheap + " simulate " + scenario + " --out " + (work / "segheap").string() + " --quiet --threads 2"), 0);
  ASSERT_EQ(run(segheap + " export liggghts " + scenario + " --out " + (work / "deck").string() + " >/dev/null"), 0);
  ASSERT_EQ(run("cd " + (work / "deck").string() +
                " && mpirun --allow-run-as-root --oversubscribe -np 2 liggghts -in in.segheap -log log.txt >screen.txt 2>&1"),
            0);
  ASSERT_EQ(run(segheap + " import liggghts " + (work / "deck/post/final.liggghts").string() + " --out " +
                (work / "liggghts.snap").string()),
            0);
  const auto ours = snapshot::read_snapshot(work / "segheap/final.snap");
  const auto theirs = snapshot::read_snapshot(work / "liggghts.snap");
  const HeapFigures a = figures(ours), b = figures(theirs);
  std::printf("segheap : %zu bodies, t = %.3f s, bed height %.2f mm, packing %.3f, repose %.1f° (%d flanks)\n", ours.bodies.size(),
              ours.time, a.height_mm, a.packing, a.angle_deg, a.flanks);
  std::printf("LIGGGHTS: %zu bodies, t = %.3f s, bed height %.2f mm, packing %.3f, repose %.1f° (%d flanks)\n", theirs.bodies.size(),
              theirs.time, b.height_mm, b.packing, b.angle_deg, b.flanks);
  // measured 2026-12-14 (2 threads / 2 ranks): segheap 10.89 mm, 0.576, 25.9° (flanks 24.3°
  // and 27.5°); LIGGGHTS 11.13 mm, 0.575, 27.2° (27.0°, 27.5°). The tolerances are the
  // scatter of one pour: ~1 diameter in height, ±0.03 in packing, ±3° in angle (the two
  // flanks of one heap differ by 3° in segheap).
  EXPECT_EQ(ours.bodies.size(), theirs.bodies.size());
  EXPECT_NEAR(a.height_mm, b.height_mm, 0.10 * b.height_mm);  // 10 % (one diameter is ~9 % of it)
  EXPECT_NEAR(a.packing, b.packing, 0.03);
  ASSERT_EQ(a.flanks, 2);
  ASSERT_EQ(b.flanks, 2);
  EXPECT_NEAR(a.angle_deg, b.angle_deg, 3.0);
}
