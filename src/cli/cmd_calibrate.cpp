// `segheap calibrate rolling SCENARIO --target-angle DEG [--values ...]`: the rolling friction
// of the sphere model calibrated against an angle of repose (study/calibrate_rolling.hpp).
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "study/calibrate_rolling.hpp"

namespace cli {

namespace {
struct CalibrateArgs {
  std::string scenario, out, values = "0.01,0.05,0.10", fit = "linear";
  double target = 0;
  int jobs = 0, threads = 0;
  double checkpoint_every = 60;
  bool force = false, no_check = false, quiet = false;
};

void print(const study::RollingCalibration& c, double target) {
  std::printf("\n  %-8s %8s %8s %8s %10s %8s\n", "mu_r", "left", "right", "angle", "peak mm", "wall s");
  auto row = [](const char* tag, const study::HeapAngle& h) {
    auto f = [](const std::optional<double>& v) {
      char b[16];
      if (!v) return std::string("-");
      std::snprintf(b, sizeof b, "%.1f", *v);
      return std::string(b);
    };
    std::printf("  %-8.4f %8s %8s %8.1f %10.1f %8.0f %s\n", h.mu_r, f(h.left_deg).c_str(), f(h.right_deg).c_str(), h.angle_deg,
                h.peak_height_mm, h.wall_s, tag);
  };
  for (const auto& h : c.points) row("", h);
  if (c.check) row("(check)", *c.check);
  std::printf("  fit: angle = %.3f %+.3f mu_r", c.fit.coefficients[0], c.fit.coefficients[1]);
  if (c.fit.coefficients.size() > 2) std::printf(" %+.3f mu_r^2", c.fit.coefficients[2]);
  std::printf(", r2 %.3f\n", c.fit.r2);
  if (c.calibrated()) {
    std::printf("  calibrated: mu_r = %.4f for %.1f deg", c.solution.x, target);
    if (c.check) std::printf("; the check heap gives %.1f deg (%+.1f)", c.check->angle_deg, c.check->angle_deg - target);
    std::printf("\n");
  } else {
    std::printf("  not calibrated: %s\n", c.solution.explanation.c_str());
  }
}
}  // namespace

Action add_calibrate(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  auto* cmd = app.add_subcommand("calibrate", "Calibrate a model against an angle of repose (the paper's Figs. 6 and 7)");
  cmd->require_subcommand(1);
  auto* rolling = cmd->add_subcommand("rolling", "Rolling friction of the sphere model against a target angle of repose");
  rolling->footer(
      "One heap per value (every particle pair's rolling friction set to it, particle-particle and\n"
      "particle-wall together), each heap's angle of repose (mean of both flanks), a trend through\n"
      "the points, the value where it meets the target, and one check heap there. Outputs in --out:\n"
      "calibration.json, calibration.png, rolling-calibrated.toml (include it in place of the file\n"
      "holding the scenario's interactions), runs/ (each a simulate folder). Re-running resumes.\n"
      "Exit 3 when the target is outside the range the values reach (the plot is still written).\n"
      "Example: segheap calibrate rolling assets/scenarios/calibrate-TAED-rolling.toml --target-angle 36");
  rolling->add_option("SCENARIO", a->scenario, "the sphere model's heap (a single-species heap calibrates that species)")->required();
  rolling->add_option("--target-angle", a->target, "angle of repose to reach (degrees)")->required();
  rolling->add_option("--values", a->values, "rolling friction values to run")->capture_default_str();
  rolling->add_option("--fit", a->fit, "trend through the points: linear or quadratic")->capture_default_str();
  rolling->add_option("--out", a->out, "output folder (default out/calibrate-rolling-SCENARIO)");
  rolling->add_option("--jobs", a->jobs, "heaps run at once (default: one per core, at most the runs)");
  rolling->add_option("--threads", a->threads, "threads per heap (default: the cores shared among the jobs)");
  rolling->add_option("--checkpoint-every", a->checkpoint_every, "wall seconds between each heap's checkpoints")->capture_default_str();
  rolling->add_flag("--no-check", a->no_check, "skip the check heap at the calibrated value");
  rolling->add_flag("--force", a->force, "run again heaps whose folder holds another scenario");
  rolling->add_flag("--quiet", a->quiet, "no progress lines");
  return [a] {
    study::RollingCalibrationOptions o;
    o.scenario = a->scenario;
    o.target_deg = a->target;
    o.values = core::parse_doubles(a->values, "--values");
    if (a->fit == "linear") o.fit_degree = 1;
    else if (a->fit == "quadratic") o.fit_degree = 2;
    else throw core::InputError("--fit", "expected linear or quadratic, got '" + a->fit + "'");
    if (a->jobs < 0) throw core::InputError("--jobs", "must be >= 0");
    if (a->threads < 0) throw core::InputError("--threads", "must be >= 0");
    if (!(a->checkpoint_every >= 0)) throw core::InputError("--checkpoint-every", "must be >= 0");
    o.check_run = !a->no_check;
    o.out = a->out.empty() ? std::filesystem::path("out") / ("calibrate-rolling-" + o.scenario.stem().string()) : std::filesystem::path(a->out);
    o.runs.jobs = a->jobs;
    o.runs.threads = a->threads;
    o.runs.checkpoint_every_s = a->checkpoint_every;
    o.runs.force = a->force;
    if (!a->quiet) o.runs.progress = [](const std::string& s) { std::cerr << "  " << s << "\n" << std::flush; };
    std::printf("segheap calibrate rolling  %s -> %.1f deg, values %s\n", a->scenario.c_str(), a->target, a->values.c_str());
    std::fflush(stdout);
    study::RollingCalibration c;
    try {
      c = study::calibrate_rolling(o);
    } catch (const study::Interrupted& e) {
      std::cerr << "segheap: " << e.what() << "\n";
      return 1;
    }
    print(c, a->target);
    std::printf("  results      %s/ (calibration.json, calibration.png%s, runs/)\n", o.out.string().c_str(),
                c.calibrated() ? ", rolling-calibrated.toml" : "");
    return c.calibrated() ? 0 : 3;
  };
}

}  // namespace cli
