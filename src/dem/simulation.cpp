#include "dem/simulation.hpp"

#include <chrono>
#include <cmath>
#include <omp.h>

#include "dem/step.hpp"

namespace dem {

RunSummary run(const Model& model, State& s, const RunOptions& o) {
  const int threads = o.threads > 0 ? o.threads : (model.threads > 0 ? model.threads : omp_get_num_procs());
  omp_set_num_threads(threads);
  const auto t0 = std::chrono::steady_clock::now();
  const double dt = model.time_step;
  const auto steps = static_cast<std::int64_t>(std::llround(o.duration / dt));
  const std::int64_t first = s.steps;
  const auto snapshot_steps =
      model.snapshot_every > 0 ? std::max<std::int64_t>(1, std::llround(model.snapshot_every / dt)) : std::int64_t(0);
  compute_forces(model, s);
  if (o.on_snapshot) o.on_snapshot(s);
  auto last_progress = t0;
  for (std::int64_t k = 1; k <= steps; ++k) {
    step(model, s);
    const bool last = k == steps;
    if (o.on_snapshot && (last || (snapshot_steps && (s.steps - first) % snapshot_steps == 0))) o.on_snapshot(s);
    if (o.on_progress && (k & 255) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::seconds(1)) {
        last_progress = now;
        o.on_progress(s, std::chrono::duration<double>(now - t0).count());
      }
    }
  }
  RunSummary r;
  r.steps = s.steps - first;
  r.time_step = dt;
  r.simulated_s = r.steps * dt;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.bodies = s.n_alive();
  r.spheres = s.n_spheres();
  r.sphere_steps_per_s = r.wall_s > 0 ? double(r.spheres) * double(r.steps) / r.wall_s : 0;
  r.bodies_lost = s.bodies_lost;
  r.neighbour_builds = s.neighbours.builds;
  r.kinetic_energy = kinetic_energy(model, s);
  r.threads = threads;
  return r;
}

}  // namespace dem
