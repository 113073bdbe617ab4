#include "study/calibrate_rolling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "core/invocation.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "report/gnuplot.hpp"
#include "scenario/variant.hpp"

namespace study {

namespace {
std::string run_name(double mu) {
  char b[48];
  std::snprintf(b, sizeof b, "mu-%.4f", mu);
  return b;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

const char* kind_name(TargetSolution::Kind k) {
  switch (k) {
    case TargetSolution::Kind::found: return "found";
    case TargetSolution::Kind::below_range: return "below_range";
    case TargetSolution::Kind::above_range: return "above_range";
    case TargetSolution::Kind::flat: return "flat";
    case TargetSolution::Kind::not_monotone: return "not_monotone";
  }
  return "?";
}

void check_options(const RollingCalibrationOptions& o) {
  if (!(o.target_deg > 0 && o.target_deg < 90)) throw core::InputError("--target-angle", "must be between 0 and 90 degrees");
  for (double v : o.values)
    if (!(std::isfinite(v) && v >= 0 && v < 1)) throw core::InputError("--values", "rolling friction values must be in [0, 1)");
  if (std::set<double>(o.values.begin(), o.values.end()).size() != o.values.size())
    throw core::InputError("--values", "a value is given twice");
}
}  // namespace

RollingCalibration calibrate_rolling(const RollingCalibrationOptions& o) {
  check_options(o);
  auto values = o.values;
  std::sort(values.begin(), values.end());
  std::vector<PlannedRun> plan;
  for (double mu : values) {
    scenario::ScenarioEdits e;
    e.rolling_friction = mu;
    plan.push_back({"mu_r " + fmt("%.4f", mu), o.out / "runs" / run_name(mu), scenario::self_contained_scenario(o.scenario, e)});
  }
  // the fit needs enough points: refuse before anything runs
  {
    std::vector<double> y(values.size(), 0);
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = double(i);
    fit_polynomial(values, y, o.fit_degree);
  }
  run_all_finished(plan, o.runs);

  RollingCalibration c;
  std::vector<double> x, y;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    auto h = measure_heap(plan[i].dir, values[i]);
    x.push_back(h.value), y.push_back(h.angle_deg);
    c.points.push_back(h);
  }
  c.fit = fit_polynomial(x, y, o.fit_degree);
  // a change smaller than the points' own scatter about the trend, or than half a degree (the
  // resolution of a flank fit), cannot pick a value
  const double min_change = std::max(0.5, 2 * c.fit.rms_residual);
  c.solution = solve_for(c.fit, o.target_deg, values.front(), values.back(), min_change);

  if (c.calibrated() && o.check_run) {
    scenario::ScenarioEdits e;
    e.rolling_friction = c.solution.x;
    const std::vector<PlannedRun> check{{"check mu_r " + fmt("%.4f", c.solution.x), o.out / "runs" / ("check-" + run_name(c.solution.x)),
                                         scenario::self_contained_scenario(o.scenario, e)}};
    run_all_finished(check, o.runs);
    c.check = measure_heap(check[0].dir, c.solution.x);
  }

  // calibration.json
  nlohmann::json j = {{"tool", "segheap calibrate rolling"},
                      {"version", SEGHEAP_VERSION},
                      {"command", core::invocation()},
                      {"scenario", o.scenario.string()},
                      {"varied", "rolling_friction of every interaction a particle takes part in (particle-particle and "
                                 "particle-wall together)"},
                      {"angle", "mean of the two flanks' line fits (segheap repose)"},
                      {"target_angle", o.target_deg}};
  for (const auto& h : c.points) j["values"].push_back(heap_json(h, "mu_r"));
  j["fit"] = {{"kind", o.fit_degree == 1 ? "linear" : "quadratic"},
              {"coefficients", c.fit.coefficients},
              {"r2", c.fit.r2},
              {"rms_residual_deg", c.fit.rms_residual}};
  j["solution"] = {{"status", kind_name(c.solution.kind)},
                   {"explanation", c.solution.explanation},
                   {"angle_range", {c.solution.reached_lo, c.solution.reached_hi}}};
  j["mu_r"] = c.calibrated() ? nlohmann::json(c.solution.x) : nlohmann::json(nullptr);
  j["check"] = c.check ? heap_json(*c.check, "mu_r") : nlohmann::json(nullptr);
  if (c.check) j["check"]["angle_minus_target"] = c.check->angle_deg - o.target_deg;

  core::StagedOutput out(o.out);
  out.write("calibration.json", j.dump(1) + "\n");
  if (c.calibrated()) {
    scenario::ScenarioEdits e;
    e.rolling_friction = c.solution.x;
    const std::string header = "# Rolling friction calibrated by segheap calibrate rolling: mu_r = " + fmt("%.4f", c.solution.x) +
                               " on every particle pair,\n# reaching the target angle " + fmt("%.2f", o.target_deg) +
                               " deg on the trend (calibration.json). Include this file in place of the\n"
                               "# file(s) that held the scenario's [[interaction]] tables.";
    out.write("rolling-calibrated.toml", scenario::interactions_include(o.scenario, e, header));
  }
  report::TrendChart chart;
  chart.title = "Angle of repose against rolling friction (" + o.scenario.filename().string() + ")";
  chart.x_label = "rolling friction coefficient mu_r (every particle pair)";
  chart.y_label = "angle of repose (deg, mean of both flanks)";
  chart.x = x, chart.y = y;
  chart.points_label = "heaps";
  for (int i = 0; i <= 100; ++i) {
    const double xv = values.front() + (values.back() - values.front()) * i / 100.0;
    chart.fit_x.push_back(xv), chart.fit_y.push_back(c.fit(xv));
  }
  chart.fit_label = std::string(o.fit_degree == 1 ? "linear" : "quadratic") + " fit, r2 = " + fmt("%.3f", c.fit.r2);
  chart.target = o.target_deg;
  chart.target_label = "target " + fmt("%.1f deg", o.target_deg);
  if (c.check) {
    chart.check_x = c.check->value, chart.check_y = c.check->angle_deg;
    chart.check_label = "check heap at mu_r = " + fmt("%.4f", c.check->value);
  }
  out.path("calibration.png");
  report::run_gnuplot(report::trend_chart_script(chart, "calibration.png"), out.path("calibration.json").parent_path());
  c.files = out.commit();
  // a calibrated file from an earlier call with other inputs would now be wrong
  if (!c.calibrated()) std::filesystem::remove(o.out / "rolling-calibrated.toml");
  return c;
}

}  // namespace study
