// A finished heap run measured: its angle of repose (both flanks, from the settled bodies, as
// `segheap repose`) and what it cost (from its summary.json), for the calibrations and the study.
#pragma once
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

namespace study {

struct HeapAngle {
  double value = 0;             // the swept parameter of the run (mu_r, spheres per clump)
  std::optional<double> left_deg, right_deg;
  double angle_deg = 0;         // mean of the flanks found
  double peak_height_mm = 0;
  // cost, from summary.json
  std::size_t bodies = 0, spheres = 0;
  double time_step = 0, wall_s = 0;
  std::int64_t steps = 0;
  std::filesystem::path run_dir;
};

// A run's wall seconds from its summary.json: over every stretch of a resumed run where the
// summary knows them (wall_seconds_whole_run), else those of its last process (wall_seconds).
double summary_wall_seconds(const nlohmann::json& summary);

// Reads run_dir/final.snap and run_dir/summary.json; RunError when the bodies have no flank.
HeapAngle measure_heap(const std::filesystem::path& run_dir, double value);
// A heap given by its snapshot alone: the cost comes from STEM.summary.json beside it, or
// summary.json beside a final.snap (a simulate folder), when there is one; else it stays 0.
HeapAngle measure_snapshot(const std::filesystem::path& snapshot, double value);

// {value_key: value, angle_left, angle_right, angle, peak_height_mm, bodies, spheres,
//  time_step, steps, wall_seconds, run}
nlohmann::json heap_json(const HeapAngle& h, const std::string& value_key);

}  // namespace study
