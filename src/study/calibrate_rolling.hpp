// `segheap calibrate rolling`: the sphere model's rolling friction calibrated against an angle
// of repose (the paper's Fig. 7). One heap per rolling-friction value (every particle pair,
// particle-particle and particle-wall, set to the value together, as the paper ran 0.01, 0.05
// and 0.10), each heap's angle (mean of its two flanks), a trend through the points, the value
// where the trend meets the target, and one check heap at that value.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "study/fit.hpp"
#include "study/heap_angle.hpp"
#include "study/run_set.hpp"

namespace study {

struct RollingCalibrationOptions {
  std::filesystem::path scenario;
  double target_deg = 0;
  std::vector<double> values{0.01, 0.05, 0.10};
  int fit_degree = 1;           // 1: a line (the paper's trend line), 2: a quadratic
  bool check_run = true;        // run one heap at the calibrated value
  std::filesystem::path out;
  RunSetOptions runs;
};

struct RollingCalibration {
  std::vector<HeapAngle> points;
  PolynomialFit fit;
  TargetSolution solution;
  std::optional<HeapAngle> check;      // the check heap, when one ran
  std::vector<std::filesystem::path> files;  // what was written, in `out`
  bool calibrated() const { return solution.kind == TargetSolution::Kind::found; }
};

// Plans, runs (resuming what a previous call left), measures and writes calibration.json,
// calibration.png and, when the target is reached, rolling-calibrated.toml (the scenario's
// interactions with the calibrated value, to include in place of the file that held them).
// Throws InputError for bad options or a scenario that cannot be calibrated, RunError when a
// run fails; an unreached target is a result (calibrated() false), not an exception.
RollingCalibration calibrate_rolling(const RollingCalibrationOptions& options);

}  // namespace study
