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
