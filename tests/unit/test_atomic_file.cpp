#include <fstream>
#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "support/paths.hpp"

TEST(AtomicFile, WriteReplacesWholeFile) {
  const auto dir = testing_support::scratch("atomic");
  core::write_file_atomic(dir / "a.txt", "first");
  core::write_file_atomic(dir / "a.txt", "second");
  std::ifstream in(dir / "a.txt");
  std::string s((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(s, "second");
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
}

TEST(AtomicFile, UncommittedStagingLeavesNothing) {
  const auto out = testing_support::scratch("staged") / "out";
  {
    core::StagedOutput staged(out);
    staged.write("result.json", "{}");
  }  // destroyed without commit, as when an error is thrown half-way
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(AtomicFile, CommitMovesEveryFileIntoPlace) {
  const auto out = testing_support::scratch("staged2") / "out";
  core::StagedOutput staged(out);
  staged.write("a.txt", "a");
  staged.write("b.txt", "b");
  const auto files = staged.commit();
  ASSERT_EQ(files.size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(out / "a.txt"));
  EXPECT_TRUE(std::filesystem::exists(out / "b.txt"));
}

TEST(AtomicFile, AFolderInPlaceOfAnOutputStopsTheSetBeforeAnyFileMoves) {
  const auto out = testing_support::scratch("staged-folder") / "out";
  std::filesystem::create_directories(out / "b.txt");  // a folder where an output file goes
  core::StagedOutput staged(out);
  staged.write("a.txt", "a");
  staged.write("b.txt", "b");
  try {
    staged.commit();
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out / "a.txt"));  // nothing of the set moved
}

TEST(AtomicFile, AFolderInPlaceOfAFileIsNamedAsTheReason) {
  const auto dir = testing_support::scratch("atomic-folder");
  std::filesystem::create_directories(dir / "x.json");
  try {
    core::write_file_atomic(dir / "x.json", "{}");
    FAIL() << "no error";
  } catch (const core::RunError& e) {
    EXPECT_NE(std::string(e.what()).find("a folder has that name"), std::string::npos) << e.what();
  }
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++files;
  EXPECT_EQ(files, 1);  // the temporary is gone
}

TEST(AtomicFile, ASetRemovesWhatItsPreviousCommitPlacedAndThisOneDidNot) {
  const auto out = testing_support::scratch("staged-set") / "out";
  {
    core::StagedOutput staged(out, "analyse");
    staged.write("result.json", "1");
    staged.write("map_oats.png", "o");
    staged.commit();
  }
  std::ofstream(out / "notes.txt") << "the user's own file";
  {
    core::StagedOutput other(out, "layers");  // another set in the same folder keeps its files
    other.write("result_front.json", "f");
    other.commit();
  }
  {
    core::StagedOutput staged(out, "analyse");  // re-run with other species: no map_oats.png
    staged.write("result.json", "2");
    staged.write("map_raisins.png", "r");
    staged.commit();
  }
  EXPECT_FALSE(std::filesystem::exists(out / "map_oats.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "map_raisins.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "notes.txt"));
  EXPECT_TRUE(std::filesystem::exists(out / "result_front.json"));
}

TEST(AtomicFile, StagingLeftByAKilledProcessIsRemovedByTheNextOne) {
  const auto out = testing_support::scratch("staged-killed") / "out";
  // a pid no process has (above the kernel's pid_max of 2^22)
  std::filesystem::create_directories(out / ".staging-99999999-1234" / "half");
  std::filesystem::create_directories(out / ".staging-not-a-pid");
  core::StagedOutput staged(out);
  staged.write("a.txt", "a");
  staged.commit();
  EXPECT_FALSE(std::filesystem::exists(out / ".staging-99999999-1234"));
  EXPECT_TRUE(std::filesystem::exists(out / ".staging-not-a-pid"));  // not ours to judge
}
