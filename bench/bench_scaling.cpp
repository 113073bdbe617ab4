// The engine's cost as the work grows: sphere-steps per second of a packed bed of 2,000 to
// ~700,000 spheres (single spheres, and five-sphere clumps), the bed's footprint growing with
// the count (20 layers high, 16 mm deep, as a heap's box), its memory per sphere (contact
// history included), and the cost of a checkpoint of the largest state.
//   build/bench/bench_scaling [THREADS] [CSV] [KINDS] [SIZES]
// (defaults: all cores, build/bench/scaling.csv, spheres,clumps, 2000,8000,32000,128000,700000)
// bench/scaling.sh runs it and draws bench/scaling.png.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

// A lattice of bodies exactly touching in a box that fits it, at rest: gravity presses each
// column onto the floor, so each body touches the ones above and below (and the same share
// of the bed touches at every size; a compressed or shaken lattice relaxes from its free
// ends, which in a short bed reach the middle within the run and in a long one do not).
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
  const double k = 1.0;  // spacing: touching
  long made = 0;
  for (int iz = 0; iz < nz && made < bodies; ++iz)
    for (long ix = 0; ix < nx && made < bodies; ++ix)
      for (int iy = 0; iy < ny && made < bodies; ++iy, ++made) {
        dem::InitialBody b;
        b.position = dem::Vec3(5e-4 + sx / 2 + k * sx * ix, 5e-4 + sy / 2 + k * sy * iy, sz / 2 + k * sz * iz);
        bed.model.bodies.push_back(b);
      }
  return bed;
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : omp_get_num_procs();
  const std::string csv = argc > 2 ? argv[2] : "build/bench/scaling.csv";
  const std::string kinds = argc > 3 ? argv[3] : "spheres,clumps";
  std::vector<long> sizes;
  for (std::string list = argc > 4 ? argv[4] : "2000,8000,32000,128000,700000"; !list.empty();) {
    const auto comma = list.find(',');
    sizes.push_back(std::stol(list.substr(0, comma)));
    list = comma == std::string::npos ? "" : list.substr(comma + 1);
  }
  omp_set_num_threads(threads);
  std::ofstream out(csv);
  out << "kind,spheres,bodies,sphere_steps_per_s,bytes_per_sphere,pairs_per_sphere,contacts_per_sphere,builds\n";
  std::printf("%d thread(s), 300 steps per size\n%-8s %9s %9s %16s %14s %8s %8s %7s\n", threads, "kind", "spheres", "bodies",
              "sphere-steps/s", "bytes/sphere", "pairs/sph", "cont/sph", "builds");
  for (const bool clumps : {false, true})
    for (const long n : sizes) {
      if (kinds.find(clumps ? "clumps" : "spheres") == std::string::npos) continue;
      Bed bed = make_bed(n, clumps);
      // every size the same 300 steps from the same start (so the same contacts: a bed run
      // longer relaxes and opens some), repeated on a fresh state for the small ones; the
      // median rate
      const int reps = int(std::clamp(4e6 / double(n), 1.0, 15.0));
      std::vector<double> rates;
      dem::State s;
      std::int64_t builds = 0, contacts = 0;
      for (int r = 0; r < reps; ++r) {
        s = dem::initial_state(bed.model);
        dem::compute_forces(bed.model, s);
        for (int k = 0; k < 20; ++k) dem::step(bed.model, s);  // warm: shares balanced, caches filled
        const auto builds0 = s.neighbours.builds;
        const auto t0 = Clock::now();
        dem::StepDiagnostics diag;
        for (int k = 0; k < 300; ++k) diag = dem::step(bed.model, s);
        rates.push_back(double(s.n_spheres()) * 300 / seconds_since(t0));
        builds = s.neighbours.builds - builds0, contacts = diag.contacts;
      }
      std::sort(rates.begin(), rates.end());
      const double rate = rates[rates.size() / 2];
      const double bytes = double(dem::state_bytes(s)) / double(s.n_spheres());
      const double pairs = double(s.neighbours.partner.size()) / double(s.n_spheres());
      const double touching = double(contacts) / double(s.n_spheres());
      std::printf("%-8s %9zu %9zu %16.4g %14.0f %8.2f %8.2f %7lld\n", clumps ? "clumps" : "spheres", s.n_spheres(), s.n_bodies(), rate,
                  bytes, pairs, touching, static_cast<long long>(builds));
      out << (clumps ? "clumps" : "spheres") << ',' << s.n_spheres() << ',' << s.n_bodies() << ',' << rate << ',' << bytes << ','
          << pairs << ',' << touching << ',' << builds << '\n';
      std::fflush(stdout);
      if (clumps && n == sizes.back()) {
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
