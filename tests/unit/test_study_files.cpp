// Every study shipped in assets/studies reads, and every model in it names a scenario that
// compiles or snapshots that exist: a study that would fail on its first heap after hours of
// another model's runs is caught here.
#include <gtest/gtest.h>

#include <filesystem>

#include "scenario/scenario.hpp"
#include "study/study_file.hpp"

TEST(StudyFiles, EveryShippedStudyReadsAndItsModelsResolve) {
  const auto dir = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "assets/studies";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    const auto name = entry.path().filename().string();
    // the tiny study's includes are fragments of it, not studies
    if (name.rfind("tiny-", 0) == 0) continue;
    ++files;
    study::StudySpec spec;
    ASSERT_NO_THROW(spec = study::read_study(entry.path())) << name;
    EXPECT_FALSE(spec.models.empty()) << name;
    for (const auto& m : spec.models) {
      if (m.from_snapshots()) {
        for (const auto& s : m.snapshots) EXPECT_TRUE(std::filesystem::is_regular_file(s)) << name << ": " << s;
        continue;
      }
      EXPECT_NO_THROW(scenario::load_scenario(m.scenario)) << name << ": " << m.name << ": " << m.scenario;
    }
  }
  EXPECT_GE(files, 6);
}
