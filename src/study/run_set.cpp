#include "study/run_set.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <sys/types.h>
#include <signal.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/process.hpp"
#include "snapshot/checkpoint.hpp"
#include "study/heap_angle.hpp"

namespace study {

namespace {
std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double wall_of(const std::filesystem::path& dir) {
  try {
    std::ifstream in(dir / "summary.json");
    return summary_wall_seconds(nlohmann::json::parse(in));
  } catch (const std::exception&) {
    return 0;
  }
}

std::atomic<int> g_signal{0};
void on_signal(int sig) { g_signal = sig; }

// SIGINT and SIGTERM caught while the runs go on (each run checkpoints on the SIGTERM it is
// sent, so an interrupted set resumes); the previous handlers come back on every path out
struct SignalGuard {
  using Handler = void (*)(int);
  Handler old_int, old_term;
  SignalGuard() {
    g_signal = 0;
    old_int = std::signal(SIGINT, on_signal);
    old_term = std::signal(SIGTERM, on_signal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  }
};

struct Active {
  std::size_t index;
  pid_t pid;
  std::chrono::steady_clock::time_point started;
};
}  // namespace

// A checkpoint left by an extension cut short (its checksum not the one the summary names) is a
// run to resume.
bool run_finished(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(dir / "summary.json") || !std::filesystem::exists(dir / "final.snap")) return false;
  const auto left = snapshot::checkpoint_checksum(dir / "checkpoint.bin");
  if (!left) return !std::filesystem::exists(dir / "checkpoint.bin");
  try {
    std::ifstream in(dir / "summary.json");
    const auto j = nlohmann::json::parse(in);
    return j.value("checkpoint_checksum", std::string()) == *left;
  } catch (const std::exception&) {
    return false;
  }
}

std::string last_line_of(const std::filesystem::path& p) {
  const std::string s = read_text(p);
  std::size_t end = s.find_last_not_of("\r\n ");
  if (end == std::string::npos) return "";
  std::size_t start = s.find_last_of("\r\n", end);
  return s.substr(start == std::string::npos ? 0 : start + 1, end + 1 - (start == std::string::npos ? 0 : start + 1));
}

Parallelism choose_parallelism(std::size_t n_runs, int cores, int jobs, int threads) {
  cores = std::max(1, cores);
  Parallelism p{jobs, threads};
  if (p.jobs <= 0) p.jobs = std::max(1, std::min(cores, int(n_runs)));
  // several runs side by side scale better than one run on several threads
  if (p.threads <= 0) p.threads = std::max(1, cores / p.jobs);
  return p;
}

std::vector<RunOutcome> run_all(const std::vector<PlannedRun>& runs, const RunSetOptions& options) {
  const auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  // first every folder, so a changed scenario stops the command before anything runs
  std::vector<bool> todo(runs.size(), true);
  std::vector<RunOutcome> out(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    const auto file = r.dir / "scenario.toml";
    if (!std::filesystem::exists(file)) continue;
    if (read_text(file) != r.scenario_text) {
      if (!options.force)
        throw core::InputError(file.string(), "holds another scenario than this run needs (the input changed since it ran); "
                                              "remove the folder or pass --force to run it again");
      std::filesystem::remove_all(r.dir);
      continue;
    }
    if (run_finished(r.dir)) {
      todo[i] = false;
      out[i].status = RunOutcome::Status::already_done;
      out[i].wall_s = wall_of(r.dir);
    }
  }
  if (options.before_writing) options.before_writing();
  std::size_t n_todo = 0;
  for (bool t : todo) n_todo += t;
  const auto par = choose_parallelism(n_todo, int(std::thread::hardware_concurrency()), options.jobs, options.threads);
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (!todo[i]) say(runs[i].label + ": done before (" + runs[i].dir.string() + ")");
  if (n_todo)
    say("running " + std::to_string(n_todo) + " run" + (n_todo > 1 ? "s" : "") + ", " + std::to_string(par.jobs) +
        " at a time on " + std::to_string(par.threads) + " thread" + (par.threads > 1 ? "s" : "") + " each");

  const std::string exe = core::self_executable().string();
  std::vector<Active> active;
  std::size_t next = 0;
  const SignalGuard guard;
  bool stopping = false;
  auto last_report = std::chrono::steady_clock::now();
  while (true) {
    if (g_signal.load() && !stopping) {
      stopping = true;  // no new run; the running ones checkpoint and stop
      say("interrupted: stopping the running heaps at their next step (each writes its checkpoint)");
      for (const auto& a : active) ::kill(a.pid, SIGTERM);
    }
    while (!stopping && next < runs.size() && int(active.size()) < par.jobs) {
      const std::size_t i = next++;
      if (!todo[i]) continue;
      const auto& r = runs[i];
      std::filesystem::create_directories(r.dir);
      const auto file = r.dir / "scenario.toml";
      std::vector<std::string> argv{exe, "simulate"};
      const bool resume = std::filesystem::exists(r.dir / "checkpoint.bin");
      if (resume) {
        argv.insert(argv.end(), {"--resume", r.dir.string()});
      } else {
        core::write_file_atomic(file, r.scenario_text);
        argv.insert(argv.end(), {file.string(), "--out", r.dir.string()});
      }
      argv.insert(argv.end(), {"--threads", std::to_string(par.threads), "--checkpoint-every",
                               std::to_string(options.checkpoint_every_s)});
      int err = 0;
      const pid_t pid = core::start_process(argv, {{}, r.dir / "simulate.log", r.dir / "progress.log"}, &err);
      if (pid == 0) throw core::RunError(core::start_failure_text(err, exe));
      say(r.label + ": " + (resume ? "resumed from its checkpoint" : "started") + " in " + r.dir.string());
      active.push_back({i, pid, std::chrono::steady_clock::now()});
    }
    if (active.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (std::size_t k = 0; k < active.size();) {
      core::ProcessResult res;
      if (!core::poll_process(active[k].pid, res)) {
        ++k;
        continue;
      }
      const auto& r = runs[active[k].index];
      auto& o = out[active[k].index];
      if (res.ok() && run_finished(r.dir)) {
        o.status = RunOutcome::Status::finished;
        o.wall_s = wall_of(r.dir);
        char b[64];
        std::snprintf(b, sizeof b, "%.0f s", o.wall_s);
        say(r.label + ": finished (" + b + " wall)");
      } else if (res.exit_code == 1 && std::filesystem::exists(r.dir / "checkpoint.bin")) {
        o.status = RunOutcome::Status::interrupted;
        o.message = "interrupted; its checkpoint is kept";
        say(r.label + ": interrupted (checkpoint kept)");
      } else {
        o.status = RunOutcome::Status::failed;
        o.message = last_line_of(r.dir / "progress.log");
        if (o.message.empty()) o.message = core::failure_text(res, exe);
        say(r.label + ": failed: " + o.message);
      }
      active.erase(active.begin() + std::ptrdiff_t(k));
    }
    // each running run's own progress line (simulated time, percent, ETA), every 10 s
    const auto now = std::chrono::steady_clock::now();
    if (now - last_report > std::chrono::seconds(10)) {
      last_report = now;
      for (const auto& a : active) {
        const std::string line = last_line_of(runs[a.index].dir / "progress.log");
        if (!line.empty()) say(runs[a.index].label + ": " + line);
      }
    }
  }
  if (stopping)
    for (std::size_t i = 0; i < runs.size(); ++i)
      if (todo[i] && out[i].status == RunOutcome::Status::failed && out[i].message.empty())
        out[i] = {RunOutcome::Status::interrupted, "not started", 0};
  return out;
}

std::vector<RunOutcome> run_all_finished(const std::vector<PlannedRun>& runs, const RunSetOptions& options) {
  const auto outcomes = run_all(runs, options);
  for (const auto& o : outcomes)
    if (o.status == RunOutcome::Status::interrupted)
      throw Interrupted("interrupted; the heaps wrote their checkpoints: run the same command again to resume");
  for (std::size_t i = 0; i < outcomes.size(); ++i)
    if (outcomes[i].status == RunOutcome::Status::failed)
      throw core::RunError(runs[i].label + " failed: " + outcomes[i].message + " (" + runs[i].dir.string() + ")");
  return outcomes;
}

}  // namespace study
