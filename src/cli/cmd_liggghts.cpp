// `segheap export liggghts SCENARIO --out DIR` and `segheap import liggghts DUMP... --out SNAPSHOT`:
// hand an experiment to LIGGGHTS (MPI, for runs too big for one machine) and bring its
// dumps back as a segheap snapshot.
#include <cstdio>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "scenario/scenario.hpp"
#include "snapshot/liggghts_export.hpp"
#include "snapshot/liggghts_import.hpp"

namespace cli {

Action add_export(CLI::App& app) {
  struct Args {
    std::string scenario, out;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("export", "Export a scenario to another DEM engine");
  cmd->require_subcommand(1);
  auto* lg = cmd->add_subcommand("liggghts", "A LIGGGHTS 3.8 deck (in.segheap), its wall meshes (STL) and type map for the same experiment");
  lg->add_option("SCENARIO", a->scenario, "scenario file (TOML)")->required();
  lg->add_option("--out", a->out, "folder for the deck (created; files in it are replaced)")->required();
  lg->footer(
      "Example:\n  segheap export liggghts assets/scenarios/paper-rolling.toml --out deck\n"
      "  (cd deck && mpirun -np 4 liggghts -in in.segheap)\n"
      "  segheap import liggghts deck/post/final.liggghts --out heap.snap\n"
      "Settings LIGGGHTS cannot reproduce are refused with the reason (exit 2).");
  return [a] {
    const dem::Model model = scenario::load_scenario(a->scenario);
    const auto deck = snapshot::export_liggghts(model, a->scenario);
    core::StagedOutput out(a->out);
    for (const auto& [name, content] : deck.files) out.write(name, content);
    out.commit();
    std::int64_t bodies = 0;
    for (const auto& f : model.factories) bodies += f.total();
    std::printf("wrote %s/%s (+ %zu files): %lld bodies to insert, time step %.3g s, %.3g s simulated\n", a->out.c_str(),
                snapshot::kDeckFile, deck.files.size() - 1, static_cast<long long>(bodies), model.time_step, model.duration);
    for (const auto& n : deck.notes) std::printf("  note: %s\n", n.c_str());
    std::printf("run:  (cd %s && mpirun -np RANKS liggghts -in %s)\nback: segheap import liggghts %s/post/final.liggghts --out final.snap\n",
                a->out.c_str(), snapshot::kDeckFile, a->out.c_str());
    return 0;
  };
}

Action add_import(CLI::App& app) {
  struct Args {
    std::vector<std::string> dumps;
    std::string out, map;
    std::int64_t step = -1;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("import", "Import another DEM engine's output as a segheap snapshot");
  cmd->require_subcommand(1);
  auto* lg = cmd->add_subcommand("liggghts", "LIGGGHTS dump custom text files or custom/vtk legacy files -> a segheap snapshot");
  lg->add_option("DUMP", a->dumps, "dump files (per-rank files of one step are merged)")->required();
  lg->add_option("--out", a->out, "snapshot to write (.snap)")->required();
  lg->add_option("--map", a->map, "type map (default: segheap-map.json beside the dump or up to two folders above)");
  lg->add_option("--step", a->step, "timestep to import (default: the last one in the dumps)");
  lg->footer("Example:\n  segheap import liggghts deck/post/final.liggghts --out heap.snap && segheap render heap.snap");
  return [a] {
    std::vector<std::filesystem::path> dumps(a->dumps.begin(), a->dumps.end());
    std::filesystem::path map_file = a->map;
    if (map_file.empty()) {
      const auto found = snapshot::find_map_for(dumps.front());
      if (!found)
        throw core::InputError(a->dumps.front(), std::string("no ") + snapshot::kMapFile +
                                                     " beside it or above it: give the exported deck's map with --map");
      map_file = *found;
    }
    const auto map = snapshot::read_map(map_file);
    const auto r = snapshot::import_liggghts(dumps, map, a->step >= 0 ? std::optional<std::int64_t>(a->step) : std::nullopt);
    snapshot::write_snapshot(a->out, r.snapshot);
    std::printf("%s: step %lld (t = %.4g s) of %zu in the dumps, %zu bodies from %zu spheres (types from %s; largest fit error %.2g µm)\n",
                a->out.c_str(), static_cast<long long>(r.step), r.snapshot.time, r.steps_available.size(),
                r.snapshot.bodies.size(), r.atoms, map_file.string().c_str(), r.max_fit_error * 1e6);
    return 0;
  };
}

}  // namespace cli
