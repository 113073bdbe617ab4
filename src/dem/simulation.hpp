// Running a model for a stretch of simulated time, with callbacks for snapshots and progress.
#pragma once
#include <cstdint>
#include <functional>

#include "dem/model.hpp"
#include "dem/state.hpp"

namespace dem {

struct RunOptions {
  double duration = 0;        // s simulated from the state's current time
  int threads = 0;            // 0: the model's, else all cores
  std::function<void(const State&)> on_snapshot;  // at t = 0, every snapshot_every, and the end
  std::function<void(const State&, double wall_s)> on_progress;  // about once a second
};

struct RunSummary {
  std::int64_t steps = 0;
  double time_step = 0, simulated_s = 0, wall_s = 0;
  std::size_t bodies = 0, spheres = 0;
  double sphere_steps_per_s = 0;
  std::int64_t bodies_lost = 0, neighbour_builds = 0;
  double kinetic_energy = 0;
  int threads = 0;
};

RunSummary run(const Model& model, State& state, const RunOptions& options);

}  // namespace dem
