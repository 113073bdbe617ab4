// `segheap layers SNAPSHOT`: particle-number CoV in thin layers parallel to the front wall.
#include <iostream>
#include <memory>

#include "analysis/snapshot_bodies.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "report/layers_report.hpp"

namespace cli {

namespace {
struct LayersArgs {
  std::string snapshot, out;
  double bin_mm = 10, min_coverage = 0.9;
  std::vector<std::string> layers;
  int realisations = 100, grid_offsets = 4;
  unsigned long seed = 1;
  std::string draw = "binomial";
};
}  // namespace

Action add_layers(CLI::App& app) {
  auto a = std::make_shared<LayersArgs>();
  auto* cmd = app.add_subcommand("layers", "Count bodies in 3-D bins of thin layers: CoV per species and its random-mixture baseline");
  cmd->add_option("SNAPSHOT", a->snapshot, "segheap snapshot (.snap)")->required();
  cmd->add_option("--bin-mm", a->bin_mm, "bin side in x and z, mm")->capture_default_str();
  cmd->add_option("--layer", a->layers,
                  "NAME:FROM_MM:TO_MM, depth from the front wall; repeat for more layers "
                  "(default: front:0:2 and middle, 2 mm about half the box depth)");
  cmd->add_option("--min-coverage", a->min_coverage, "fraction of a bin's volume the heap must fill")->capture_default_str();
  cmd->add_option("--grid-offsets", a->grid_offsets,
                  "N: also the CoV on N x N grids shifted by bin/N (mean and range in result.json; 0: not)")
      ->capture_default_str();
  cmd->add_option("--realisations", a->realisations, "random-mixture realisations")->capture_default_str();
  cmd->add_option("--seed", a->seed, "random-mixture seed")->capture_default_str();
  cmd->add_option("--baseline-draw", a->draw, "binomial | normal (as the paper did)")->capture_default_str();
  cmd->add_option("--out", a->out, "output folder (default: SNAPSHOT's folder/layers)");
  return [a] {
    if (a->realisations < 1) throw core::InputError("--realisations", "must be >= 1");
    const auto snap = snapshot::read_snapshot(a->snapshot);
    const auto sb = analysis::snapshot_bodies(snap);
    if (sb.bodies.empty()) throw core::InputError(a->snapshot, "the snapshot holds no bodies");
    std::vector<analysis::LayerSpec> specs;
    for (const auto& l : a->layers) specs.push_back(analysis::parse_layer(l));
    if (specs.empty()) {
      const double mid = (sb.y_max - sb.y_min) * 500;  // mm from the front wall
      specs.push_back({"front", 0, 2});
      specs.push_back({"middle", mid - 1, mid + 1});
    }
    analysis::LayerOptions o;
    o.bin_mm = a->bin_mm;
    o.min_coverage = a->min_coverage;
    o.box_x_min = sb.x_min, o.box_x_max = sb.x_max, o.floor_z = sb.floor_z, o.front_y = sb.y_min;
    o.grid_offset_steps = a->grid_offsets;
    o.baseline.realisations = a->realisations;
    o.baseline.seed = a->seed;
    if (a->draw == "normal") o.baseline.draw = analysis::BaselineDraw::Normal;
    else if (a->draw != "binomial") throw core::InputError("--baseline-draw", "expected binomial or normal, got '" + a->draw + "'");
    std::vector<analysis::LayerResult> results;
    for (const auto& s : specs) results.push_back(analysis::layer_bins(sb.bodies, sb.names, s, o));
    std::filesystem::path out = a->out;
    if (out.empty()) out = std::filesystem::path(a->snapshot).parent_path() / "layers";
    const auto files = report::write_layers(results, out, a->snapshot, (sb.x_max - sb.x_min) * 1000);
    std::cout << report::layers_summary_text(results);
    std::cout << "Results in " << std::filesystem::absolute(out).string() << "/ (" << files.size() << " files: result.json, bins.csv, maps)\n";
    return 0;
  };
}

}  // namespace cli
