// The engine's cost as the work grows: sphere-steps per second of a packed bed of 2,000 to
// ~700,000 spheres (single spheres, and five-sphere clumps), the bed's footprint growing with
// the count (20 layers high, 16 mm deep, as a heap's box), its memory per sphere (contact
// history included), and the cost of a checkpoint of the largest state.
//   build/bench/bench_scaling [THREADS] [CSV]      (defaults: all cores, build/bench/scaling.csv)
// bench/scaling.sh runs it and draws bench/scaling.png.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "dem/state.hpp"
#include "dem/step.hpp"
#include "scenario/scenario.hpp"
#include "snapshot/checkpoint.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Bed {
  dem::Model model;
  std::string text;
};

// A lattice of bodies just touching (0.1 % overlap) in a box that fits it, each with a small
// random velocity so that the bed shifts and its list is rebuilt now and then.
Bed make_bed(long spheres, bool clumps) {
  const double r = 5e-4;  // sphere radius (clump: centre sphere 4e-4, arms 3e-4)
  const double sx = clumps ? 1.4e-3 : 2 * r, sy = sx, sz = clumps ? 0.8e-3 : 2 * r;
  const int per_body = clumps ? 5 : 1;
  const long bodies = spheres / per_body;
  const int ny = int(0.016 / sy), nz = 20;
  const long nx = (bodies + long(ny) * nz - 1) / (long(ny) * nz);
  const double w = nx * sx + 1e-3, d = ny * sy + 1e-3, h = nz * sz + 2e-3;
  char dom[256];
  std::snprintf(dom, sizeof dom, "domain = { min = [-0.001, -0.001, -0.001], max = [%.6f, %.6f, %.6f] }\n", w + 1e-3, d + 1e-3,
                2 * h);
  std::string t = "[simulation]\nduration = 1.0\ntime_step = 2e-6\nmax_overlap = 0.3\n" + std::string(dom) +
                  "[[material]]\nname = \"M\"\ndensity = 1000.0\nshear_modulus = 10e6\npoisson_ratio = 0.25\n"
                  "[[interaction]]\nmaterials = [\"M\", \"M\"]\nrestitution = 0.3\nsliding_friction = 0.5\n"
                  "rolling_friction = 0.05\nrolling_model = \"cdt\"\n";
  t += clumps ? "[[shape]]\nname = \"b\"\nmaterial = \"M\"\nspheres = [[0.0, 0.0, 0.0, 4e-4], [4e-4, 0.0, 0.0, 3e-4], "
                "[-4e-4, 0.0, 0.0, 3e-4], [0.0, 4e-4, 0.0, 3e-4], [0.0, -4e-4, 0.0, 3e-4]]\n"
              : "[[shape]]\nname = \"b\"\nmaterial = \"M\"\nspheres = [[0.0, 0.0, 0.0, 5e-4]]\n";
  char box[256];
  std::snprintf(box, sizeof box, "[[wall]]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [%.6f, %.6f, %.6f]\nopen = [\"z+\"]\nmaterial = \"M\"\n",
                w, d, h);
  t += box;
  Bed bed{scenario::compile_scenario_text(t, "bed.toml"), t};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jiggle(-0.02, 0.02);
  const double k = 0.999;  // spacing: just touching
  long made = 0;
  for (int iz = 0; iz < nz && made < bodies; ++iz)
    for (long ix = 0; ix < nx && made < bodies; ++ix)
      for (int iy = 0; iy < ny && made < bodies; ++iy, ++made) {
        dem::InitialBody b;
        b.position = dem::Vec3(5e-4 + sx / 2 + k * sx * ix, 5e-4 + sy / 2 + k * sy * iy, sz / 2 + k * sz * iz);
        b.velocity = dem::Vec3(jiggle(rng), jiggle(rng), jiggle(rng));
        bed.model.bodies.push_back(b);
      }
  return bed;
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : omp_get_num_procs();
  const std::string csv = argc > 2 ? argv[2] : "build/bench/scaling.csv";
  omp_set_num_threads(threads);
  std::ofstream out(csv);
  out << "kind,spheres,bodies,sphere_steps_per_s,bytes_per_sphere,pairs_per_sphere,builds\n";
  std::printf("%d thread(s)\n%-8s %9s %9s %16s %14s %8s %7s\n", threads, "kind", "spheres", "bodies", "sphere-steps/s",
              "bytes/sphere", "pairs/sph", "builds");
  for (const bool clumps : {false, true})
    for (const long n : {2000L, 8000L, 32000L, 128000L, 700000L}) {
      Bed bed = make_bed(n, clumps);
      dem::State s = dem::initial_state(bed.model);
      dem::compute_forces(bed.model, s);
      for (int k = 0; k < 20; ++k) dem::step(bed.model, s);  // warm: shares balanced, caches filled
      const auto builds0 = s.neighbours.builds;
      // at least 200 steps and 3 s
      const auto t0 = Clock::now();
      long steps = 0;
      while (steps < 200 || seconds_since(t0) < 3.0) {
        dem::step(bed.model, s);
        ++steps;
      }
      const double rate = double(s.n_spheres()) * double(steps) / seconds_since(t0);
      const double bytes = double(dem::state_bytes(s)) / double(s.n_spheres());
      const double pairs = double(s.neighbours.partner.size()) / double(s.n_spheres());
      std::printf("%-8s %9zu %9zu %16.4g %14.0f %8.2f %7lld\n", clumps ? "clumps" : "spheres", s.n_spheres(), s.n_bodies(), rate,
                  bytes, pairs, static_cast<long long>(s.neighbours.builds - builds0));
      out << (clumps ? "clumps" : "spheres") << ',' << s.n_spheres() << ',' << s.n_bodies() << ',' << rate << ',' << bytes << ','
          << pairs << ',' << (s.neighbours.builds - builds0) << '\n';
      std::fflush(stdout);
      if (clumps && n == 700000L) {
        // the checkpoint of the largest state: write, size, read back
        const auto file = std::filesystem::temp_directory_path() / "segheap-bench-scaling.checkpoint";
        snapshot::RunRecord rec;
        rec.scenario_path = "bed.toml";
        rec.scenario_text = bed.text;
        rec.duration = 1.0;
        const auto w0 = Clock::now();
        snapshot::write_checkpoint(file, rec, s);
        const double write_s = seconds_since(w0);
        const auto size = std::filesystem::file_size(file);
        const auto r0 = Clock::now();
        const auto back = snapshot::read_checkpoint(file);
        const double read_s = seconds_since(r0);
        std::filesystem::remove(file);
        std::printf("checkpoint of %zu spheres: %.1f MiB (%.0f bytes per sphere), written in %.2f s, read in %.2f s\n",
                    back.second.n_spheres(), double(size) / 1048576.0, double(size) / double(s.n_spheres()), write_s, read_s);
      }
    }
  return 0;
}
