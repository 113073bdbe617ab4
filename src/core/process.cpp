#include "core/process.hpp"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include "core/error.hpp"

extern char** environ;

namespace core {

namespace {
// posix_spawn's attributes and file actions, released on every path out
struct SpawnSetup {
  posix_spawn_file_actions_t actions;
  SpawnSetup() { posix_spawn_file_actions_init(&actions); }
  ~SpawnSetup() { posix_spawn_file_actions_destroy(&actions); }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
  void check(int rc, const char* what) {
    if (rc != 0) throw RunError(std::string("cannot prepare a child process (") + what + "): " + std::strerror(rc));
  }
  // absolute, so a change of folder cannot move it; the descriptor must survive the exec (no
  // O_CLOEXEC); posix_spawn_file_actions_addopen copies the path
  void redirect(int fd, const std::filesystem::path& file) {
    if (file.empty()) return;
    const auto path = std::filesystem::absolute(file);
    check(posix_spawn_file_actions_addopen(&actions, fd, path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), "redirect");
  }
};
}  // namespace

pid_t start_process(const std::vector<std::string>& argv, const ProcessOptions& options, int* spawn_error) {
  if (argv.empty()) throw RunError("start_process: empty argv");
  SpawnSetup setup;
  setup.redirect(STDOUT_FILENO, options.stdout_file);
  setup.redirect(STDERR_FILENO, options.stderr_file);
  if (!options.cwd.empty()) setup.check(posix_spawn_file_actions_addchdir_np(&setup.actions, options.cwd.c_str()), "chdir");
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &setup.actions, nullptr, args.data(), environ);
  if (spawn_error) *spawn_error = rc;
  return rc == 0 ? pid : 0;  // not started: the program, its folder or a redirection could not be had
}

bool poll_process(pid_t pid, ProcessResult& result, bool block) {
  int status = 0;
  pid_t got;
  while ((got = ::waitpid(pid, &status, block ? 0 : WNOHANG)) < 0)
    if (errno != EINTR) throw RunError("cannot wait for child " + std::to_string(pid) + ": " + std::strerror(errno));
  if (got == 0) return false;
  result.started = true;
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return true;
}

ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options) {
  ProcessResult result;
  const pid_t pid = start_process(argv, options, &result.spawn_error);
  if (pid == 0) return result;
  poll_process(pid, result, true);
  return result;
}

std::string start_failure_text(int spawn_error, const std::string& program) {
  std::string text = "cannot start " + program + " (" + std::strerror(spawn_error) + ")";
  const std::string deleted = " (deleted)";
  if (program.size() > deleted.size() && program.compare(program.size() - deleted.size(), deleted.size(), deleted) == 0)
    text += ": segheap was replaced on disk while this command ran; run the same command again (finished work is kept)";
  return text;
}

std::string failure_text(const ProcessResult& r, const std::string& program) {
  if (!r.started) return start_failure_text(r.spawn_error, program);
  if (r.signal > 0) return "killed by signal " + std::to_string(r.signal) + " (" + strsignal(r.signal) + ")";
  return "exit " + std::to_string(r.exit_code);
}

std::filesystem::path self_executable() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw RunError("cannot find the segheap executable (/proc/self/exe): " + ec.message());
  return p;
}

std::string shell_display(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    bool plain = !a.empty();
    for (unsigned char c : a)
      if (!(std::isalnum(c) || std::strchr("-_./=:,+@%", c))) plain = false;
    if (plain) {
      out += a;
      continue;
    }
    out += '\'';
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

}  // namespace core
