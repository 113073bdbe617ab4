// `segheap calibrate rolling SCENARIO --target-angle DEG [--values ...]`: the rolling friction
// of the sphere model calibrated against an angle of repose (study/calibrate_rolling.hpp);
// `segheap calibrate clumps SCENARIO --shapes ...`: the angle against spheres per clump
// (study/calibrate_clumps.hpp).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "cli/heap_commands.hpp"
#include "core/text.hpp"
#include "study/calibrate_clumps.hpp"
#include "study/calibrate_rolling.hpp"

namespace cli {

namespace {
struct CalibrateArgs {
  std::string scenario, out, values = "0.01,0.05,0.10", fit = "linear", shapes;
  double target = 0;
  int jobs = 0, threads = 0;
  double checkpoint_every = 60;
  bool force = false, no_check = false, quiet = false;
};

// the options both calibrations share: how the heaps run
void add_run_options(CLI::App* sub, CalibrateArgs& a) {
  sub->add_option("--out", a.out, "output folder (default out/calibrate-KIND-SCENARIO)");
  sub->add_option("--jobs", a.jobs, "heaps run at once (default: one per core, at most the runs)");
  sub->add_option("--threads", a.threads, "threads per heap (default: the cores shared among the jobs)");
  sub->add_option("--checkpoint-every", a.checkpoint_every, "wall seconds between each heap's checkpoints")->capture_default_str();
  sub->add_flag("--force", a.force, "run again heaps whose folder holds another scenario");
  sub->add_flag("--quiet", a.quiet, "no progress lines");
}

study::RunSetOptions run_options(const CalibrateArgs& a) {
  if (a.jobs < 0) throw core::InputError("--jobs", "must be >= 0");
  if (a.threads < 0) throw core::InputError("--threads", "must be >= 0");
  if (!(a.checkpoint_every >= 0)) throw core::InputError("--checkpoint-every", "must be >= 0");
  study::RunSetOptions r;
  r.jobs = a.jobs;
  r.threads = a.threads;
  r.checkpoint_every_s = a.checkpoint_every;
  r.force = a.force;
  if (!a.quiet) r.progress = [](const std::string& s) { std::cerr << "  " << s << "\n" << std::flush; };
  return r;
}

std::filesystem::path out_dir(const CalibrateArgs& a, const std::string& kind) {
  if (!a.out.empty()) return a.out;
  return std::filesystem::path("out") / ("calibrate-" + kind + "-" + std::filesystem::path(a.scenario).stem().string());
}

void print(const study::RollingCalibration& c, double target) {
  std::printf("\n  %-8s %8s %8s %8s %10s %8s\n", "mu_r", "left", "right", "angle", "peak mm", "wall s");
  auto row = [](const char* tag, const study::HeapAngle& h) {
    auto f = [](const std::optional<double>& v) {
      char b[16];
      if (!v) return std::string("-");
      std::snprintf(b, sizeof b, "%.1f", *v);
      return std::string(b);
    };
    std::printf("  %-8.4f %8s %8s %8.1f %10.1f %8.0f %s\n", h.value, f(h.left_deg).c_str(), f(h.right_deg).c_str(), h.angle_deg,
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
  rolling->add_flag("--no-check", a->no_check, "skip the check heap at the calibrated value");
  add_run_options(rolling, *a);
  auto* clumps = cmd->add_subcommand("clumps", "Angle of repose against spheres per clump, with each heap's cost");
  clumps->footer(
      "The same heap once per clump template: the scenario's factories pour each shape in turn (same\n"
      "count); a shape the scenario does not define is taken from assets/clumps/NAME.toml. Outputs in\n"
      "--out: clumps.json (angle, spheres, time step, steps, wall time per shape), clumps.png, runs/.\n"
      "Example: segheap calibrate clumps assets/scenarios/calibrate-TAED-clumps.toml --shapes TAED-1,TAED-3,TAED-5,TAED-10");
  clumps->add_option("SCENARIO", a->scenario, "a heap pouring one shape")->required();
  clumps->add_option("--shapes", a->shapes, "clump templates to pour, comma-separated")->required();
  add_run_options(clumps, *a);
  return [a, clumps] {
    if (clumps->parsed()) {
      study::ClumpSweepOptions o;
      o.scenario = a->scenario;
      o.shapes = core::split(a->shapes, ',');
      for (const auto& sh : o.shapes)
        if (sh.empty()) throw core::InputError("--shapes", "an empty shape name in '" + a->shapes + "'");
      o.out = out_dir(*a, "clumps");
      o.runs = run_options(*a);
      const auto lock = lock_when_writing(o.runs, o.out);
      std::printf("segheap calibrate clumps  %s, shapes %s\n", a->scenario.c_str(), a->shapes.c_str());
      std::fflush(stdout);
      study::ClumpSweep c;
      if (interrupted([&] { c = study::calibrate_clumps(o); })) return 1;
      std::printf("\n  %-10s %7s %7s %7s %7s %9s %10s %9s %8s\n", "shape", "sph/body", "left", "right", "angle", "spheres",
                  "time step", "steps", "wall s");
      for (std::size_t i = 0; i < c.heaps.size(); ++i) {
        const auto& h = c.heaps[i];
        std::printf("  %-10s %7.0f %7.1f %7.1f %7.1f %9zu %10.3g %9lld %8.0f\n", c.shapes[i].c_str(), h.value,
                    h.left_deg.value_or(NAN), h.right_deg.value_or(NAN), h.angle_deg, h.spheres, h.time_step,
                    static_cast<long long>(h.steps), h.wall_s);
      }
      std::printf("  results      %s/ (clumps.json, clumps.png, runs/)\n", o.out.string().c_str());
      return 0;
    }
    study::RollingCalibrationOptions o;
    o.scenario = a->scenario;
    o.target_deg = a->target;
    o.values = core::parse_doubles(a->values, "--values");
    if (a->fit == "linear") o.fit_degree = 1;
    else if (a->fit == "quadratic") o.fit_degree = 2;
    else throw core::InputError("--fit", "expected linear or quadratic, got '" + a->fit + "'");
    o.check_run = !a->no_check;
    o.out = out_dir(*a, "rolling");
    o.runs = run_options(*a);
    const auto lock = lock_when_writing(o.runs, o.out);
    std::printf("segheap calibrate rolling  %s -> %.1f deg, values %s\n", a->scenario.c_str(), a->target, a->values.c_str());
    std::fflush(stdout);
    study::RollingCalibration c;
    if (interrupted([&] { c = study::calibrate_rolling(o); })) return 1;
    print(c, a->target);
    std::printf("  results      %s/ (calibration.json, calibration.png%s, runs/)\n", o.out.string().c_str(),
                c.calibrated() ? ", rolling-calibrated.toml" : "");
    return c.calibrated() ? 0 : 3;
  };
}

}  // namespace cli
