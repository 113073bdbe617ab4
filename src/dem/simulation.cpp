#include "dem/simulation.hpp"

#include <chrono>
#include <cmath>
#include <omp.h>

#include "dem/factory.hpp"
#include "dem/step.hpp"

namespace dem {
namespace {

// Kinetic energy per live body (and the fastest body's speed), checked every so many steps for
// the settled criterion.
constexpr std::int64_t kSettledCheckEvery = 100;

bool settled_now(const Model& model, State& s) {
  const SettledStop& st = model.settled;
  if (!st.enabled) return false;
  if (st.after_insertion && !factories_finished(s)) return false;
  const std::size_t n = s.n_alive();
  const bool below = n == 0 || (kinetic_energy(model, s) / double(n) < st.kinetic_energy_per_body &&
                                (st.max_speed <= 0 || max_body_speed(s) < st.max_speed));
  if (!below) {
    s.settled_since = -1;
    return false;
  }
  if (s.settled_since < 0) s.settled_since = s.time;
  return s.time - s.settled_since >= st.hold;
}

}  // namespace

RunSummary run(const Model& model, State& s, const RunOptions& o) {
  const int threads = o.threads > 0 ? o.threads : (model.threads > 0 ? model.threads : omp_get_num_procs());
  omp_set_num_threads(threads);
  const auto t0 = std::chrono::steady_clock::now();
  const double dt = model.time_step;
  const auto end_step = static_cast<std::int64_t>(std::llround(o.duration / dt));
  const std::int64_t first = s.steps;
  const auto snapshot_steps =
      model.snapshot_every > 0 ? std::max<std::int64_t>(1, std::llround(model.snapshot_every / dt)) : std::int64_t(0);
  RunSummary r;
  r.stop_reason = "duration";
  if (!o.resumed) {
    if (!s.factories.empty()) run_factories(model, s);
    compute_forces(model, s);
    if (o.on_snapshot) o.on_snapshot(s);
  }
  auto last_progress = t0, last_checkpoint = t0;
  double sphere_steps = 0;  // summed step by step: a pour's sphere count grows as it runs
  double contacts = 0, listed = 0;  // the same for the contacts and the neighbour list's pairs
  ThreadGovernor governor(threads, o.adapt_threads);
  double governed_to = 0, thread_steps = 0;  // (sphere-steps the governor has been told of)
  while (s.steps < end_step) {
    const StepDiagnostics d = step(model, s);
    sphere_steps += double(s.n_spheres());
    contacts += double(d.contacts);
    listed += s.neighbours.start.empty() ? 0.0 : double(s.neighbours.start.back());
    thread_steps += governor.threads();
    if ((s.steps & 15) == 0) {
      const int before = governor.threads();
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (governor.update(sphere_steps - governed_to, wall) != before) omp_set_num_threads(governor.threads());
      governed_to = sphere_steps;
    }
    const bool settled = model.settled.enabled && s.steps % kSettledCheckEvery == 0 && settled_now(model, s);
    const bool last = s.steps == end_step || settled;
    if (o.on_snapshot && (last || (snapshot_steps && s.steps % snapshot_steps == 0))) o.on_snapshot(s);
    if (settled) {
      r.stop_reason = "settled";
      break;
    }
    if ((s.steps & 63) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (o.on_progress && now - last_progress > std::chrono::seconds(1)) {
        last_progress = now;
        o.on_progress(s, std::chrono::duration<double>(now - t0).count());
      }
      if (o.on_checkpoint_due && model.checkpoint_every > 0 &&
          std::chrono::duration<double>(now - last_checkpoint).count() >= model.checkpoint_every) {
        last_checkpoint = now;
        o.on_checkpoint_due(s);
      }
    }
    if (o.should_stop && o.should_stop(s)) {
      r.stop_reason = "interrupted";
      break;
    }
  }
  r.steps = s.steps - first;
  r.time_step = dt;
  r.simulated_s = s.time;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.bodies = s.n_alive();
  r.spheres = s.n_spheres();
  r.sphere_steps_per_s = r.wall_s > 0 ? sphere_steps / r.wall_s : 0;
  r.contacts_per_sphere = sphere_steps > 0 ? contacts / sphere_steps : 0;
  r.listed_pairs_per_sphere = sphere_steps > 0 ? listed / sphere_steps : 0;
  r.bodies_lost = s.bodies_lost;
  r.neighbour_builds = s.neighbours.builds;
  r.kinetic_energy = kinetic_energy(model, s);
  r.threads = threads;
  r.mean_threads = r.steps > 0 ? thread_steps / double(r.steps) : threads;
  r.thread_changes = governor.changes();
  return r;
}

}  // namespace dem
