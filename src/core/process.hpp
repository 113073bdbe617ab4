// Running another program with an argv, never through a shell: no word of an argument is
// ever parsed, expanded or substituted, whatever characters a name or path holds.
#pragma once
#include <filesystem>
#include <string>
#include <sys/types.h>
#include <vector>

namespace core {

struct ProcessOptions {
  std::filesystem::path cwd;          // working directory of the child; empty: ours
  std::filesystem::path stdout_file;  // where its output goes; empty: ours; "/dev/null" to drop it
  std::filesystem::path stderr_file;  // likewise for its error stream
};

// How a finished child ended: its exit status, or the signal that killed it.
struct ProcessResult {
  bool started = false;  // false: the program, the folder or a redirection failed (spawn_error)
  int spawn_error = 0;   // errno of that failure
  int exit_code = -1;    // valid when exited
  int signal = 0;        // > 0: killed by this signal
  bool ok() const { return started && signal == 0 && exit_code == 0; }
};

// Runs argv[0] (looked up on PATH when it has no slash) with argv as its arguments and
// waits for it. A child that could not start is reported in the result, not thrown.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options = {});

// The same in two halves, for children that run side by side: start_process returns the
// child's pid (0 when it could not start: `spawn_error` says why), poll_process whether it has
// ended (without blocking unless `block`), filling `result` when it has.
pid_t start_process(const std::vector<std::string>& argv, const ProcessOptions& options, int* spawn_error);
bool poll_process(pid_t pid, ProcessResult& result, bool block = false);

// How a child that did not succeed ended, for a message: "exit 3", "killed by signal 9
// (Killed)", or "cannot start PROGRAM (No such file or directory)", with the likeliest cause
// when PROGRAM is this executable replaced on disk since it started (a rebuild or an upgrade:
// /proc/self/exe then names the old file "... (deleted)").
std::string failure_text(const ProcessResult& r, const std::string& program);
std::string start_failure_text(int spawn_error, const std::string& program);

// This executable's own path (/proc/self/exe), to run its subcommands as children.
std::filesystem::path self_executable();

// `argv` as a person would type it in a POSIX shell (each word single-quoted where it needs
// to be): for showing a command, never for running one.
std::string shell_display(const std::vector<std::string>& argv);

}  // namespace core
