// Text from inputs reaches gnuplot as data only: every hostile name prints back as typed
// and runs nothing, and the charts draw with such names in every text field.
#include <cmath>
#include <csignal>
#include <fstream>
#include <gtest/gtest.h>

#include "core/process.hpp"
#include "report/gnuplot.hpp"
#include "support/paths.hpp"

namespace {
std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}
// names as a hostile file could hold them; CANARY is created in the current folder if any runs
std::vector<std::string> hostile_names() {
  return {"`touch CANARY`",
          "$(touch CANARY)",
          "\"; system(\"touch CANARY\"); print \"",
          "'; system('touch CANARY'); print '",
          "@touch",
          "trailing backslash\\",
          "x\nsystem(\"touch CANARY\")",
          "100% {a}^2 _b & %s %n",
          "\xc2\xb5m \xc2\xb1 sd",
          "EOD",
          "v1.0 = 2.5% at 0.05 \\0560",
          ""};
}
}  // namespace

TEST(Gnuplot, HostileStringsPrintBackAsTypedAndRunNothing) {
  if (!report::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const auto dir = testing_support::scratch("gnuplot-strings");
  std::string script = "set print \"-\"\n", expected;
  for (const auto& name : hostile_names()) {
    script += "print " + report::gnuplot_string(name) + "\n";
    std::string shown = name;
    for (auto& c : shown)
      if (c == '\n') c = ' ';  // control characters become spaces, so a name stays on its line
    expected += shown + "\n";
  }
  std::ofstream(dir / "print.gp") << script;
  const auto run = core::run_process({"gnuplot", "print.gp"}, {dir, dir / "out.txt", dir / "err.txt"});
  ASSERT_TRUE(run.ok()) << read(dir / "err.txt");
  EXPECT_EQ(read(dir / "out.txt"), expected);
  EXPECT_FALSE(std::filesystem::exists(dir / "CANARY"));
}

TEST(Gnuplot, ChartsDrawWithHostileNamesInEveryTextFieldAndAHostileFolder) {
  if (!report::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const auto names = hostile_names();
  const auto dir = testing_support::scratch("gnuplot-charts") / "$(touch CANARY) `touch CANARY` \"x\" 'y'";
  std::filesystem::create_directories(dir);
  report::CovChart chart;
  chart.title = names[0] + names[2];
  chart.species = {names[1], names[7]};
  for (std::size_t j = 2; j < names.size(); ++j) {
    chart.sources.push_back(names[j]);
    chart.cov.push_back({0.1 * double(j), 0.2});
    chart.baseline.push_back({0.05, NAN});
    chart.baseline_sd.push_back({0.01, NAN});
  }
  report::run_gnuplot(report::cov_chart_script(chart, "cov.png"), dir);
  EXPECT_GT(std::filesystem::file_size(dir / "cov.png"), 1000u);

  report::BinMap map;
  map.title = names[3] + names[6];
  map.colour_label = names[4] + names[5];
  map.bin_mm = 10;
  map.col = {0, 1, 1};
  map.row = {0, 0, 1};
  map.value = {0.2, 0.5, 0.9};
  report::run_gnuplot(report::bin_map_script(map, "map.png"), dir);
  EXPECT_GT(std::filesystem::file_size(dir / "map.png"), 1000u);

  for (const auto& d : {dir, dir.parent_path()}) EXPECT_FALSE(std::filesystem::exists(d / "CANARY")) << d;
  EXPECT_FALSE(std::filesystem::exists(dir / "plot.gp"));  // the script and its log are cleaned up
  EXPECT_FALSE(std::filesystem::exists(dir / "gnuplot.log"));
}

TEST(Gnuplot, AFailingScriptIsOneLineNamingGnuplot) {
  if (!report::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const auto dir = testing_support::scratch("gnuplot-fail");
  try {
    report::run_gnuplot("set output \"x.png\"\nplot no_such_function(x)\n", dir);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("gnuplot failed: ", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}
