// `segheap simulate SCENARIO` / `segheap simulate --resume DIR`: load, compile, run, write
// final.csv, summary.json, snapshots, VTK; checkpoints on a wall-clock period and on
// SIGINT/SIGTERM.
#include <atomic>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "cli/commands.hpp"
#include "cli/repose_json.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/folder_lock.hpp"
#include "core/text.hpp"
#include "dem/simulation.hpp"
#include "dem/state.hpp"
#include "scenario/scenario.hpp"
#include "scenario/variant.hpp"
#include "snapshot/checkpoint.hpp"
#include "snapshot/from_state.hpp"
#include "snapshot/vtk.hpp"

namespace cli {
namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal = sig; }

struct SimulateArgs {
  std::string scenario, out, resume;
  double duration = 0, checkpoint_every = -1;
  int threads = 0;
  bool quiet = false;
};

// "2 threads", or "2 threads (1.4 on average: fewer while the cores were busy)"
std::string threads_text(const dem::RunSummary& r) {
  char b[96];
  if (r.thread_changes == 0 || r.mean_threads > r.threads - 0.05)
    std::snprintf(b, sizeof b, "%d thread%s", r.threads, r.threads == 1 ? "" : "s");
  else
    std::snprintf(b, sizeof b, "%d threads (%.1f on average: fewer while the cores were busy)", r.threads, r.mean_threads);
  return b;
}

std::string read_text(const std::string& path) {
  if (!std::filesystem::exists(path)) throw core::InputError(path, "no such scenario file");
  return core::read_text_file(path, path);
}

}  // namespace

Action add_simulate(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate", "Run a DEM scenario (TOML): final.csv, summary.json, snapshots, VTK series");
  cmd->footer("Examples:\n  segheap simulate assets/scenarios/validation/drop.toml --out out/drop\n"
              "  segheap simulate --resume out/drop        (after an interruption or a crash)\n"
              "  segheap simulate --resume out/drop --duration 2   (a run that ended at its duration, taken on)\n"
              "Open OUT/vtk/spheres.pvd in ParaView (Glyph: Sphere, scale by radius, factor 2).\n"
              "Ctrl-C (SIGINT) or SIGTERM writes OUT/checkpoint.bin and exits with code 1. A run that ends at its\n"
              "duration keeps its checkpoint, to be extended; a settled one removes it.");
  cmd->add_option("SCENARIO", a->scenario, "scenario file (TOML, see ../shared/DESIGN.md)");
  cmd->add_option("--resume", a->resume, "continue the run whose output folder this is, from its checkpoint");
  cmd->add_option("--out", a->out, "output folder (default: the scenario's output.directory)");
  cmd->add_option("--duration", a->duration, "simulated seconds from the start (default: simulation.duration; with --resume, a new end)");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: simulation.threads, 0 = all cores)");
  cmd->add_option("--checkpoint-every", a->checkpoint_every, "wall seconds between checkpoints (default: output.checkpoint_every)");
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  return [a, cmd] {
    if (a->resume.empty() == a->scenario.empty())
      throw core::InputError("SCENARIO", "give a scenario file, or --resume DIR (not both)");
    if (cmd->count("--threads") && a->threads < 0) throw core::InputError("--threads", "must be >= 0");
    snapshot::RunRecord record;
    dem::State state;
    std::filesystem::path out;
    bool resumed = false;
    if (!a->resume.empty()) {
      out = a->resume;
      auto [rec, st] = snapshot::read_checkpoint(out / "checkpoint.bin");
      record = std::move(rec);
      state = std::move(st);
      resumed = true;
      // a resumed run goes on with the scenario it started from (the checkpoint holds it as one
      // file, includes and all): an edit since, to the file or an include, would be silently
      // ignored, so it is refused. (Checkpoints from before hold the file's own text only.)
      std::error_code ec;
      if (std::filesystem::is_regular_file(record.scenario_path, ec) && read_text(record.scenario_path) != record.scenario_text) {
        std::string now;
        try {
          now = scenario::self_contained_scenario(record.scenario_path);
        } catch (const core::InputError&) {
          now.clear();  // it no longer loads: changed
        }
        if (now != record.scenario_text)
          throw core::InputError(record.scenario_path, "changed since the checkpoint in " + out.string() +
                                                           " was written, or one of its includes did (a resumed run goes on "
                                                           "with the scenario it started from): restore it, or start a new "
                                                           "run without --resume");
      }
    } else {
      record.scenario_path = a->scenario;
      read_text(a->scenario);  // (a missing or unreadable file named as such)
      record.scenario_text = scenario::self_contained_scenario(a->scenario);
    }
    dem::Model model = scenario::compile_scenario_text(record.scenario_text, record.scenario_path,
                                                       std::filesystem::path(record.scenario_path).parent_path());
    if (resumed) {
      if (cmd->count("--out")) throw core::InputError("--out", "a resumed run continues in its own folder (--resume DIR)");
      // --duration on a resume moves the end of the run (simulated seconds from its start)
      if (cmd->count("--duration")) {
        if (!(a->duration > state.time))
          throw core::InputError("--duration", "must be beyond the checkpoint's time (" + std::to_string(state.time) + " s)");
        record.duration = a->duration;
      }
      model.duration = record.duration;
      // a run that ended at its duration keeps its last checkpoint, to be extended; resumed as
      // it is, it writes its outputs again and nothing else (what a crash between the end's
      // checkpoint and its summary needs)
      if (!cmd->count("--duration") && state.steps >= std::llround(model.duration / model.time_step))
        std::cerr << "segheap: the run in " << out.string() << " is at its end (t = " << state.time
                  << " s): its outputs are written again; --duration LATER extends it\n";
      // every index read from the file, checked before a step reads it
      if (const std::string bad = dem::check_state(model, state); !bad.empty())
        throw core::InputError((out / "checkpoint.bin").string(), "does not match its scenario: " + bad);
    } else {
      if (cmd->count("--duration")) {
        if (!(a->duration > 0)) throw core::InputError("--duration", "must be > 0");
        model.duration = a->duration;
      }
      record.duration = model.duration;
      out = a->out.empty() ? model.output_directory : a->out;
    }
    if (cmd->count("--checkpoint-every")) {
      if (a->checkpoint_every < 0) throw core::InputError("--checkpoint-every", "must be >= 0");
      model.checkpoint_every = a->checkpoint_every;
    }
    // an output name taken by something of the other kind would stop the run at its end,
    // with part of its outputs written: refused before anything runs
    for (const char* file : {"final.csv", "final.snap", "summary.json", "checkpoint.bin"})
      if (std::filesystem::is_directory(out / file))
        throw core::InputError((out / file).string(), "is a folder: simulate writes a file of that name");
    for (const char* dir : {"snapshots", "vtk"})
      if (std::filesystem::exists(out / dir) && !std::filesystem::is_directory(out / dir))
        throw core::InputError((out / dir).string(), "is not a folder: simulate writes a folder of that name");
    const core::FolderLock lock(out);  // one run at a time in a folder
    // what a run killed mid-write left (its checkpoint or a snapshot half written beside the
    // whole previous one)
    for (const auto& dir : {out, out / "snapshots", out / "vtk"}) core::remove_stale_temporaries(dir);
    for (const auto& w : model.warnings) std::cerr << "segheap: warning: " << w << "\n";
    std::error_code ec;
    std::filesystem::create_directories(out / "snapshots", ec);
    std::filesystem::create_directories(out / "vtk", ec);
    if (ec) throw core::InputError(out.string(), "cannot create output folder: " + ec.message());
    if (!resumed) state = dem::initial_state(model);

    snapshot::VtkSeries vtk(out / "vtk");
    vtk.restore(record.vtk_files);
    const bool tty = ::isatty(STDERR_FILENO);
    // the run's wall time over its stretches: the earlier ones' (from the checkpoint) and this one's
    const std::optional<double> wall_before = record.wall_s;
    const auto stretch_start = std::chrono::steady_clock::now();
    auto checkpoint = [&](const dem::State& s) {
      record.vtk_files = vtk.files();
      if (wall_before)
        record.wall_s = *wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - stretch_start).count();
      snapshot::write_checkpoint(out / "checkpoint.bin", record, s);
    };
    dem::RunOptions opt;
    opt.duration = model.duration;
    opt.threads = a->threads;
    opt.resumed = resumed;
    opt.on_snapshot = [&](const dem::State& s) {
      const auto snap = snapshot::from_state(model, s);
      char name[64];
      std::snprintf(name, sizeof name, "snap_%06d.snap", record.snapshots_written++);
      snapshot::write_snapshot(out / "snapshots" / name, snap);
      vtk.add(snap);
    };
    opt.on_checkpoint_due = checkpoint;
    opt.should_stop = [](const dem::State&) { return g_signal.load() != 0; };
    // rates and ETA from this process's share of the run (a resumed run started part way)
    const std::int64_t steps_at_start = state.steps;
    const double time_at_start = state.time;
    if (!a->quiet)
      opt.on_progress = [&, steps_at_start, time_at_start](const dem::State& s, double wall) {
        const double pct = 100.0 * s.time / model.duration;
        const double done = s.time - time_at_start;
        const double eta = done > 0 ? wall * (model.duration - s.time) / done : 0;
        std::size_t inserted = 0;
        for (const auto& f : s.factories) inserted += std::size_t(f.inserted);
        char line[256];
        std::snprintf(line, sizeof line, "t = %.4f s (%.1f %%), %zu bodies in the domain (%zu inserted), %.0f steps/s, ETA %.0f s",
                      s.time, pct, s.n_alive(), inserted + model.bodies.size(), double(s.steps - steps_at_start) / wall, eta);
        if (tty) std::cerr << "\r" << line << "   " << std::flush;
        else std::cerr << line << "\n";
      };
    g_signal = 0;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const auto summary = dem::run(model, state, opt);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (!a->quiet && tty) std::cerr << "\n";
    if (summary.stop_reason == "interrupted") {
      checkpoint(state);
      std::cerr << "segheap: interrupted at t = " << state.time << " s; checkpoint written. Resume with: segheap simulate --resume "
                << out.string() << "\n";
      return 1;
    }

    const snapshot::Snapshot final_snap = snapshot::from_state(model, state);
    snapshot::write_snapshot(out / "final.snap", final_snap);
    core::write_file_atomic(out / "final.csv", snapshot::final_csv(model, state));
    std::size_t inserted = model.bodies.size();
    for (const auto& f : state.factories) inserted += std::size_t(f.inserted);
    const bool whole_known = wall_before.has_value();  // (not from a checkpoint of an older format)
    const double whole_wall = wall_before.value_or(0.0) + summary.wall_s;
    const double fastest = dem::max_body_speed(state);  // m/s: what the settled stop's max_speed tests
    nlohmann::json j = {{"tool", "segheap simulate"},
                        {"version", SEGHEAP_VERSION},
                        {"scenario", record.scenario_path},
                        {"seed", model.seed},
                        {"steps", state.steps},
                        {"time_step", summary.time_step},
                        {"time_step_auto", model.time_step_auto},
                        {"rayleigh_time", model.rayleigh_time},
                        {"simulated_s", state.time},
                        {"stop_reason", summary.stop_reason},
                        {"resumed", resumed},
                        {"wall_seconds", summary.wall_s},
                        {"wall_seconds_whole_run", whole_known ? nlohmann::json(whole_wall) : nlohmann::json(nullptr)},
                        {"threads", summary.threads},
                        {"mean_threads", summary.mean_threads},
                        {"thread_changes", summary.thread_changes},
                        {"bodies", summary.bodies},
                        {"spheres", summary.spheres},
                        {"sphere_steps_per_second", summary.sphere_steps_per_s},
                        {"contacts_per_sphere", summary.contacts_per_sphere},
                        {"listed_pairs_per_sphere", summary.listed_pairs_per_sphere},
                        {"bodies_inserted", inserted},
                        {"bodies_lost", summary.bodies_lost},
                        {"neighbour_builds", summary.neighbour_builds},
                        {"final_kinetic_energy", summary.kinetic_energy},
                        {"final_max_body_speed", fastest},
                        {"snapshots", record.snapshots_written}};
    // the angle of repose, when the bodies form a heap with a flank to fit
    const auto repose = analysis::snapshot_repose(analysis::snapshot_bodies(final_snap));
    if (repose.repose.left || repose.repose.right) j["angle_of_repose"] = repose_json(repose);
    // a run stopped by its duration can be extended (--resume OUT --duration LATER): its last
    // checkpoint is kept, and named in the summary so that a study tells it from one written
    // later by an extension cut short. A settled heap is complete: its checkpoint goes.
    const bool extendable = summary.stop_reason == "duration";
    if (extendable) {
      checkpoint(state);
      if (const auto sum = snapshot::checkpoint_checksum(out / "checkpoint.bin")) j["checkpoint_checksum"] = *sum;
    }
    core::write_file_atomic(out / "summary.json", j.dump(2) + "\n");
    if (!extendable) std::filesystem::remove(out / "checkpoint.bin", ec);
    if (!a->quiet) {
      std::printf("segheap simulate  %s\n  %lld steps of %.3g s (%.1f %% of the Rayleigh time), %zu bodies, %zu spheres, stopped by %s\n",
                  record.scenario_path.c_str(), static_cast<long long>(state.steps), summary.time_step,
                  100 * summary.time_step / model.rayleigh_time, summary.bodies, summary.spheres, summary.stop_reason.c_str());
      std::printf("  at the end: mean kinetic energy %.3g J a body, the fastest body at %.3g m/s\n",
                  summary.bodies ? summary.kinetic_energy / double(summary.bodies) : 0.0, fastest);
      std::printf("  %.2f s wall on %s, %.3g sphere-steps/s (a sphere's listed pairs %.2f, contacts %.2f); %lld bodies left the domain\n",
                  summary.wall_s, threads_text(summary).c_str(), summary.sphere_steps_per_s, summary.listed_pairs_per_sphere,
                  summary.contacts_per_sphere, static_cast<long long>(summary.bodies_lost));
      if (resumed && whole_known)
        std::printf("  %.2f s wall over the whole run, every stretch resumed from a checkpoint included\n", whole_wall);
      else if (resumed)
        std::printf("  the whole run's wall time is not known (resumed from a checkpoint of an older format)\n");
      auto flank = [](const auto& f) {
        char b[32];
        if (!f) return std::string("none");
        std::snprintf(b, sizeof b, "%.1f°", f->angle_deg);
        return std::string(b);
      };
      if (repose.repose.left || repose.repose.right)
        std::printf("  repose       left %s, right %s (segheap repose %s/final.snap)\n", flank(repose.repose.left).c_str(),
                    flank(repose.repose.right).c_str(), out.string().c_str());
      std::printf("  results      %s/ (final.csv, summary.json, final.snap, snapshots/, vtk/spheres.pvd)\n", out.string().c_str());
      if (extendable)
        std::printf("  to go on     segheap simulate --resume %s --duration LATER (its checkpoint is kept)\n", out.string().c_str());
    }
    return 0;
  };
}

}  // namespace cli
