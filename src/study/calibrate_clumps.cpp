#include "study/calibrate_clumps.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include "core/invocation.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "report/gnuplot.hpp"
#include "scenario/variant.hpp"

namespace study {

ClumpSweep calibrate_clumps(const ClumpSweepOptions& o) {
  if (o.shapes.empty()) throw core::InputError("--shapes", "name at least one clump template");
  if (std::set<std::string>(o.shapes.begin(), o.shapes.end()).size() != o.shapes.size())
    throw core::InputError("--shapes", "a shape is given twice");
  std::vector<PlannedRun> plan;
  for (const auto& shape : o.shapes) {
    scenario::ScenarioEdits e;
    e.poured_shape = shape;
    plan.push_back({shape, o.out / "runs" / core::file_safe(shape), scenario::self_contained_scenario(o.scenario, e)});
  }
  run_all_finished(plan, o.runs);
  ClumpSweep c;
  c.shapes = o.shapes;
  nlohmann::json j = {{"tool", "segheap calibrate clumps"},
                      {"version", SEGHEAP_VERSION},
                      {"command", core::invocation()},
                      {"scenario", o.scenario.string()},
                      {"angle", "mean of the two flanks' line fits (segheap repose)"}};
  report::TrendChart chart;
  chart.title = "Angle of repose and cost against spheres per clump (" + o.scenario.filename().string() + ")";
  chart.x_label = "spheres per clump";
  chart.y_label = "angle of repose (deg, mean of both flanks)";
  chart.points_label = "heaps";
  chart.y2_label = "wall time";
  chart.y2_axis_label = "wall time of the heap (s)";
  for (std::size_t i = 0; i < plan.size(); ++i) {
    auto h = measure_heap(plan[i].dir, 0);
    h.value = h.bodies ? double(h.spheres) / double(h.bodies) : 0;
    auto row = heap_json(h, "spheres_per_clump");
    row["shape"] = o.shapes[i];
    j["shapes"].push_back(row);
    chart.x.push_back(h.value), chart.y.push_back(h.angle_deg), chart.y2.push_back(h.wall_s);
    c.heaps.push_back(h);
  }
  // points joined in order of spheres per clump: a trend to read, not a fit
  std::vector<std::size_t> order(c.heaps.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return chart.x[a] < chart.x[b]; });
  for (std::size_t i : order) chart.fit_x.push_back(chart.x[i]), chart.fit_y.push_back(chart.y[i]);
  chart.fit_label = "in order of spheres per clump";
  core::StagedOutput out(o.out);
  out.write("clumps.json", j.dump(1) + "\n");
  out.path("clumps.png");
  report::run_gnuplot(report::trend_chart_script(chart, "clumps.png"), out.path("clumps.json").parent_path());
  c.files = out.commit();
  return c;
}

}  // namespace study
