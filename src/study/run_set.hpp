// A set of DEM runs, each a normal `segheap simulate` folder (scenario.toml, checkpoints,
// final.snap, summary.json), run as child processes side by side as the cores allow.
// Re-running resumes: a finished run is not redone, an interrupted one continues from its
// checkpoint, and a folder whose scenario.toml differs from the planned one is refused (or,
// with `force`, started again).
#pragma once
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace study {

struct PlannedRun {
  std::string label;            // for progress lines ("mu_r 0.050")
  std::filesystem::path dir;    // the run's folder
  std::string scenario_text;    // written to dir/scenario.toml
};

struct RunSetOptions {
  int jobs = 0;                 // runs at once; 0: one per core, at most the runs
  int threads = 0;              // threads per run; 0: the cores shared among the jobs
  double checkpoint_every_s = 60;  // wall seconds between a run's checkpoints
  bool force = false;           // restart runs whose folder holds a different scenario
  std::function<void(const std::string&)> progress;  // lines for a person; none: quiet
  // called once the inputs are checked, before anything is written (the CLI takes its
  // output folder's lock here, so a refused command leaves no folder behind); may repeat
  std::function<void()> before_writing;
};

struct RunOutcome {
  enum class Status { finished, already_done, failed, interrupted } status = Status::failed;
  std::string message;          // why it failed (the run's last error line), or empty
  double wall_s = 0;            // from its summary.json
};

// What run_all's callers throw when the set was interrupted (SIGINT, SIGTERM): every running
// heap wrote its checkpoint, and the same command resumes.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Checks every planned folder first (throws InputError naming the folder whose scenario
// changed), then runs what is not done. Returns one outcome per planned run, in order.
std::vector<RunOutcome> run_all(const std::vector<PlannedRun>& runs, const RunSetOptions& options);

// run_all, then Interrupted when a run was interrupted and RunError naming the first that
// failed: for callers that need every run finished to go on.
std::vector<RunOutcome> run_all_finished(const std::vector<PlannedRun>& runs, const RunSetOptions& options);

// Whether the run in `dir` is finished: its summary and final snapshot written, and no
// checkpoint left but the end's own (a run that stopped at its duration keeps it).
bool run_finished(const std::filesystem::path& dir);

// The last non-blank line of a log (a run's progress.log, a child's output): "" if none.
std::string last_line_of(const std::filesystem::path& log);

// How the jobs and threads are chosen for `n` runs on `cores` cores.
struct Parallelism {
  int jobs, threads;
};
Parallelism choose_parallelism(std::size_t n_runs, int cores, int jobs, int threads);

}  // namespace study
