// Nothing half-written: AtomicFile writes beside the target and renames on commit only.
#include "core/atomic_file.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, TargetAppearsOnlyOnCommit) {
  slam_test::TempDir d;
  const fs::path target = d / "out.csv";
  slam_test::write_file(target, "old\n");
  {
    AtomicFile f(target);
    f.stream() << "new\n";
    EXPECT_TRUE(fs::exists(f.temp_path()));
    EXPECT_EQ(f.temp_path().parent_path(), target.parent_path());
    EXPECT_EQ(slam_test::read_file(target), "old\n") << "replaced before commit";
    f.commit();
    EXPECT_FALSE(fs::exists(f.temp_path()));
  }
  EXPECT_EQ(slam_test::read_file(target), "new\n");
}

TEST(AtomicFile, WithoutCommitNothingIsLeft) {
  slam_test::TempDir d;
  const fs::path target = d / "out.csv";
  fs::path tmp;
  {
    AtomicFile f(target);
    f.stream() << "half";
    tmp = f.temp_path();
  }  // e.g. an exception unwound the writer
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_TRUE(fs::is_empty(d.path()));
}

TEST(AtomicFile, UnwritableDirectoryIsAnInputErrorNamingThePath) {
  slam_test::TempDir d;
  const fs::path target = d / "missing" / "out.csv";
  try {
    AtomicFile f(target);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("out.csv"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(target));
}

TEST(AtomicFile, CommitRenameReplacesAndFailsLoudly) {
  slam_test::TempDir d;
  const fs::path target = d / "dem.tif";
  const fs::path tmp = temp_sibling(target);
  EXPECT_EQ(tmp.parent_path(), target.parent_path());
  EXPECT_NE(tmp, target);
  slam_test::write_file(tmp, "grid");
  commit_rename(tmp, target);
  EXPECT_EQ(slam_test::read_file(target), "grid");
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_THROW(commit_rename(d / "never-written", d / "x.tif"), InputError);
  EXPECT_FALSE(fs::exists(d / "x.tif"));
}

}  // namespace
}  // namespace slam
