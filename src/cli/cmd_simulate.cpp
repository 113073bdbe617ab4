// `segheap simulate SCENARIO`: load, compile, run, write final.csv, summary.json, snapshots, VTK.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/simulation.hpp"
#include "dem/state.hpp"
#include "scenario/scenario.hpp"
#include "snapshot/from_state.hpp"
#include "snapshot/vtk.hpp"

namespace cli {
namespace {

struct SimulateArgs {
  std::string scenario, out;
  double duration = 0;
  int threads = 0;
  bool quiet = false;
};

}  // namespace

Action add_simulate(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate", "Run a DEM scenario (TOML): final.csv, summary.json, snapshots, VTK series");
  cmd->footer("Example:\n  segheap simulate assets/scenarios/validation/drop.toml --out out/drop\n"
              "Open OUT/vtk/spheres.pvd in ParaView (Glyph: Sphere, scale by radius, factor 2).");
  cmd->add_option("SCENARIO", a->scenario, "scenario file (TOML, see ../shared/DESIGN.md)")->required();
  cmd->add_option("--out", a->out, "output folder (default: the scenario's output.directory)");
  cmd->add_option("--duration", a->duration, "simulated seconds (default: simulation.duration)");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: simulation.threads, 0 = all cores)");
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  return [a, cmd] {
    dem::Model model = scenario::load_scenario(a->scenario);
    if (cmd->count("--duration")) {
      if (!(a->duration > 0)) throw core::InputError("--duration", "must be > 0");
      model.duration = a->duration;
    }
    if (cmd->count("--threads") && a->threads < 0) throw core::InputError("--threads", "must be >= 0");
    const std::filesystem::path out = a->out.empty() ? model.output_directory : a->out;
    for (const auto& w : model.warnings) std::cerr << "segheap: warning: " << w << "\n";
    std::error_code ec;
    std::filesystem::create_directories(out / "snapshots", ec);
    std::filesystem::create_directories(out / "vtk", ec);
    if (ec) throw core::InputError(out.string(), "cannot create output folder: " + ec.message());

    dem::State state = dem::initial_state(model);
    snapshot::VtkSeries vtk(out / "vtk");
    int n_snap = 0;
    const bool tty = ::isatty(STDERR_FILENO);
    dem::RunOptions opt;
    opt.duration = model.duration;
    opt.threads = a->threads;
    opt.on_snapshot = [&](const dem::State& s) {
      const auto snap = snapshot::from_state(model, s);
      char name[64];
      std::snprintf(name, sizeof name, "snap_%06d.snap", n_snap++);
      snapshot::write_snapshot(out / "snapshots" / name, snap);
      vtk.add(snap);
    };
    if (!a->quiet)
      opt.on_progress = [&](const dem::State& s, double wall) {
        const double pct = 100.0 * s.time / model.duration;
        const double eta = pct > 0 ? wall * (100 - pct) / pct : 0;
        char line[256];
        std::snprintf(line, sizeof line, "t = %.4f s (%.1f %%), %zu bodies, %.0f steps/s, ETA %.0f s", s.time, pct,
                      s.n_alive(), s.steps / wall, eta);
        if (tty) std::cerr << "\r" << line << "   " << std::flush;
        else std::cerr << line << "\n";
      };
    std::cerr.flush();
    const auto summary = dem::run(model, state, opt);
    if (!a->quiet && tty) std::cerr << "\n";

    snapshot::write_snapshot(out / "final.snap", snapshot::from_state(model, state));
    core::write_file_atomic(out / "final.csv", snapshot::final_csv(model, state));
    nlohmann::json j = {{"tool", "segheap simulate"},
                        {"version", SEGHEAP_VERSION},
                        {"scenario", a->scenario},
                        {"seed", model.seed},
                        {"steps", summary.steps},
                        {"time_step", summary.time_step},
                        {"time_step_auto", model.time_step_auto},
                        {"rayleigh_time", model.rayleigh_time},
                        {"simulated_s", summary.simulated_s},
                        {"wall_seconds", summary.wall_s},
                        {"threads", summary.threads},
                        {"bodies", summary.bodies},
                        {"spheres", summary.spheres},
                        {"sphere_steps_per_second", summary.sphere_steps_per_s},
                        {"bodies_inserted", model.bodies.size()},
                        {"bodies_lost", summary.bodies_lost},
                        {"neighbour_builds", summary.neighbour_builds},
                        {"final_kinetic_energy", summary.kinetic_energy},
                        {"snapshots", n_snap}};
    core::write_file_atomic(out / "summary.json", j.dump(2) + "\n");
    if (!a->quiet) {
      std::printf("segheap simulate  %s\n  %lld steps of %.3g s (%.1f %% of the Rayleigh time), %zu bodies, %zu spheres\n",
                  a->scenario.c_str(), static_cast<long long>(summary.steps), summary.time_step,
                  100 * summary.time_step / model.rayleigh_time, summary.bodies, summary.spheres);
      std::printf("  %.2f s wall on %d threads, %.3g sphere-steps/s; %lld bodies left the domain\n", summary.wall_s,
                  summary.threads, summary.sphere_steps_per_s, static_cast<long long>(summary.bodies_lost));
      std::printf("  results      %s/ (final.csv, summary.json, final.snap, snapshots/, vtk/spheres.pvd)\n", out.string().c_str());
    }
    return 0;
  };
}

}  // namespace cli
