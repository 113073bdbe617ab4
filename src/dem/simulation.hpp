// Running a model to its end time, with callbacks for snapshots, checkpoints and progress.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "dem/model.hpp"
#include "dem/state.hpp"
#include "dem/thread_governor.hpp"

namespace dem {

struct RunOptions {
  double duration = 0;        // s simulated from t = 0: the run ends at step round(duration / dt)
  int threads = 0;            // 0: the model's, else all cores; the most the run uses
  // fewer threads while that is faster (a machine whose cores are busy): thread_governor.hpp
  bool adapt_threads = adapt_threads_from_environment();
  bool resumed = false;       // the state comes from a checkpoint: its forces are already valid
  std::function<void(const State&)> on_snapshot;  // at every multiple of snapshot_every, and the end
  std::function<void(const State&, double wall_s)> on_progress;  // about once a second
  // asked after every step; returning true stops the run early (a signal, say)
  std::function<bool(const State&)> should_stop;
  std::function<void(const State&)> on_checkpoint_due;  // every checkpoint_every wall seconds
};

struct RunSummary {
  std::int64_t steps = 0;     // taken in this call
  double time_step = 0, simulated_s = 0, wall_s = 0;
  std::size_t bodies = 0, spheres = 0;
  double sphere_steps_per_s = 0;
  // the work behind a sphere-step, means over this call's steps: contacts (touching pairs,
  // each once, and wall contacts) and pairs in the neighbour list, each once, per sphere
  double contacts_per_sphere = 0, listed_pairs_per_sphere = 0;
  std::int64_t bodies_lost = 0, neighbour_builds = 0;
  double kinetic_energy = 0;
  int threads = 0;            // the most used
  double mean_threads = 0;    // over the steps, as the governor chose them
  int thread_changes = 0;
  std::string stop_reason;    // "duration", "settled" or "interrupted"
};

RunSummary run(const Model& model, State& state, const RunOptions& options);

}  // namespace dem
