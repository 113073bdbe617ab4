// core::run_process: arguments reach the child verbatim (no shell), working directory and
// redirections, a missing program, exit codes; shell_display quotes what it shows.
#include <csignal>
#include <cstring>
#include <fstream>
#include <gtest/gtest.h>

#include "core/process.hpp"
#include "support/paths.hpp"

namespace {
std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}
// arguments a shell would expand, split, substitute or run
const std::vector<std::string> kHostile = {"$(touch CANARY)", "`touch CANARY`", "a; touch CANARY", "x' \"y", "*",
                                           "two words", "back\\slash", "new\nline", "$HOME", ""};
}  // namespace

TEST(Process, ArgumentsReachTheChildVerbatim) {
  const auto dir = testing_support::scratch("process-argv");
  std::vector<std::string> argv{"printf", "[%s]"};
  argv.insert(argv.end(), kHostile.begin(), kHostile.end());
  const auto run = core::run_process(argv, {dir, dir / "out.txt", {}});
  ASSERT_TRUE(run.ok());
  std::string expected;
  for (const auto& a : kHostile) expected += "[" + a + "]";
  EXPECT_EQ(read(dir / "out.txt"), expected);
  EXPECT_FALSE(std::filesystem::exists(dir / "CANARY"));
}

TEST(Process, RunsInTheGivenFolderAndRedirectsBothStreams) {
  const auto dir = testing_support::scratch("process-cwd") / "$(touch CANARY) `x`";
  std::filesystem::create_directories(dir);
  const auto run = core::run_process({"sh", "-c", "pwd; echo oops >&2"}, {dir, dir / "out.txt", dir / "err.txt"});
  ASSERT_TRUE(run.ok());
  EXPECT_EQ(read(dir / "out.txt"), std::filesystem::canonical(dir).string() + "\n");
  EXPECT_EQ(read(dir / "err.txt"), "oops\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "CANARY"));
  EXPECT_FALSE(std::filesystem::exists(dir.parent_path() / "CANARY"));
}

TEST(Process, ReportsExitCodesSignalsAndMissingPrograms) {
  auto run = core::run_process({"sh", "-c", "exit 7"});
  EXPECT_TRUE(run.started);
  EXPECT_EQ(run.exit_code, 7);
  EXPECT_FALSE(run.ok());
  run = core::run_process({"sh", "-c", "kill -TERM $$"});
  EXPECT_EQ(run.signal, SIGTERM);
  EXPECT_FALSE(run.ok());
  run = core::run_process({"segheap-no-such-program-anywhere"});
  EXPECT_FALSE(run.started);
  EXPECT_FALSE(run.ok());
}

// What a failed child's message says: the exit code, the signal by name, or that it could not
// start, and why when it is this executable replaced on disk while a study ran.
TEST(Process, FailureTextNamesHowAChildEnded) {
  EXPECT_EQ(core::failure_text(core::run_process({"sh", "-c", "exit 7"}), "sh"), "exit 7");
  EXPECT_EQ(core::failure_text(core::run_process({"sh", "-c", "kill -TERM $$"}), "sh"),
            "killed by signal " + std::to_string(SIGTERM) + " (" + strsignal(SIGTERM) + ")");
  const std::string gone = "/no/such/segheap (deleted)";
  const std::string text = core::failure_text(core::run_process({gone}), gone);
  EXPECT_EQ(text.rfind("cannot start " + gone + " (", 0), 0u) << text;
  EXPECT_NE(text.find("replaced on disk"), std::string::npos) << text;
  EXPECT_EQ(core::failure_text(core::run_process({"/no/such/program"}), "/no/such/program").find("replaced"), std::string::npos);
}

TEST(Process, ShellDisplayQuotesEveryWordThatNeedsIt) {
  // the shown line, pasted into a shell, gives back the same words
  const auto dir = testing_support::scratch("process-display");
  const std::string shown = core::shell_display(kHostile);
  const auto run = core::run_process({"sh", "-c", "printf '[%s]' " + shown}, {dir, dir / "out.txt", {}});
  ASSERT_TRUE(run.ok());
  std::string expected;
  for (const auto& a : kHostile) expected += "[" + a + "]";
  EXPECT_EQ(read(dir / "out.txt"), expected);
  EXPECT_FALSE(std::filesystem::exists(dir / "CANARY"));
  EXPECT_EQ(core::shell_display({"analyse", "a.png", "--bin-mm", "2.5"}), "analyse a.png --bin-mm 2.5");
}
