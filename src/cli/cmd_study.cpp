// `segheap study STUDY.toml [--scale S] [--replicas N]`: the paper's workflow in one command
// (study/study.hpp). Re-running the same command resumes.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/heap_commands.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "report/html_report.hpp"
#include "study/study.hpp"

namespace cli {

namespace {
struct StudyArgs {
  std::string file, out;
  double scale = 0;
  int replicas = 0, jobs = 0, threads = 0;
  double checkpoint_every = 300;
  bool force = false, quiet = false;
};
}  // namespace

Action add_study(CLI::App& app) {
  auto a = std::make_shared<StudyArgs>();
  auto* cmd = app.add_subcommand("study", "Run a study: every model's heaps, calibration, views, layers, baselines, compare, findings");
  cmd->footer(
      "The study file names the models (scenarios) to compare on one geometry, the analysis settings\n"
      "and optionally the experiment's photo (../shared/DESIGN.md, \"The study\"; assets/studies/).\n"
      "Outputs in --out: runs/MODEL[-rN]/ (simulate folders), calibration/MODEL/, MODEL[-rN]/front-view/\n"
      "and layers/, comparison/, maps.png (each model's front view and middle layer), study.json.\n"
      "Re-running resumes: finished heaps are not redone, interrupted ones continue from their\n"
      "checkpoints; a heap whose scenario changed (the study file or the scenario edited) is refused\n"
      "unless --force.\n"
      "Example: segheap study assets/studies/tiny.toml");
  cmd->add_option("STUDY", a->file, "study file (TOML)")->required();
  cmd->add_option("--scale", a->scale, "box width and counts (squared) times S, in (0, 1] (default: the file's)");
  cmd->add_option("--replicas", a->replicas, "seeds per model (default: the file's); CoV reported as mean and sd over them");
  cmd->add_option("--out", a->out, "output folder (default out/study-NAME)");
  cmd->add_option("--jobs", a->jobs, "heaps run at once (default: one per core)");
  cmd->add_option("--threads", a->threads, "threads per heap (default: the cores shared among the jobs)");
  cmd->add_option("--checkpoint-every", a->checkpoint_every, "wall seconds between each heap's checkpoints")->capture_default_str();
  cmd->add_flag("--force", a->force, "run again heaps whose folder holds another scenario");
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  return [a, cmd] {
    study::StudyOptions o;
    o.file = a->file;
    if (cmd->count("--scale")) o.scale = a->scale;
    if (cmd->count("--replicas")) o.replicas = a->replicas;
    o.out = a->out;
    if (a->jobs < 0) throw core::InputError("--jobs", "must be >= 0");
    if (a->threads < 0) throw core::InputError("--threads", "must be >= 0");
    if (!(a->checkpoint_every >= 0)) throw core::InputError("--checkpoint-every", "must be >= 0");
    o.runs.jobs = a->jobs;
    o.runs.threads = a->threads;
    o.runs.checkpoint_every_s = a->checkpoint_every;
    o.runs.force = a->force;
    if (!a->quiet) o.runs.progress = [](const std::string& s) { std::cerr << "  " << s << "\n" << std::flush; };
    const auto lock = lock_when_writing(o.runs, study::study_output_folder(o));
    study::StudyResult r;
    if (interrupted([&] { r = study::run_study(o); })) return 1;
    // scale and replicas belong to the heaps the study runs; heaps given by snapshots are as they are
    std::string heaps;
    bool runs = false;
    for (const auto& m : r.study["models"]) {
      heaps += (heaps.empty() ? "" : ", ") + core::one_line(m["name"]) + " " + std::to_string(m["replicas"].get<int>()) +
               (m.contains("snapshots") ? " from snapshots" : "");
      runs = runs || m.contains("runs");
    }
    std::printf("segheap study  %s (%sheaps: %s)\n", a->file.c_str(),
                runs ? ("scale " + std::to_string(r.study["scale"].get<double>()).substr(0, 4) + ", ").c_str() : "", heaps.c_str());
    std::printf("%s", r.findings_table.c_str());
    std::printf("  results      %s/ (study.json, maps.png, comparison/, a folder per heap%s)\n", r.out.string().c_str(),
                runs ? ", runs/" : "");
    std::printf("  report       %s\n", report::write_folder_report(r.out).string().c_str());
    return 0;
  };
}

}  // namespace cli
