// Tests of src/io/atomic_file: commit renames the temporary file; no commit leaves nothing behind.
#include "io/atomic_file.hpp"

#include <filesystem>
#include <stdexcept>

#include <gtest/gtest.h>

#include "io/scratch.hpp"

namespace phigamma {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using test::ScratchDir;
using test::write_text;

TEST(io_AtomicOutput, TempPathIsADifferentNameInTheSameDirectory) {
  ScratchDir dir;
  AtomicOutput out(dir.file("a.h5"));
  EXPECT_EQ(out.final_path(), dir.file("a.h5"));
  EXPECT_NE(out.temp_path(), out.final_path());
  EXPECT_EQ(fs::path(out.temp_path()).parent_path(), dir.path());
  AtomicOutput other(dir.file("a.h5"));
  EXPECT_NE(other.temp_path(), out.temp_path());
}

TEST(io_AtomicOutput, CommitRenamesTempToFinal) {
  ScratchDir dir;
  const std::string final_path = dir.file("out.h5");
  AtomicOutput out(final_path);
  write_text(out.temp_path(), "complete");
  EXPECT_FALSE(fs::exists(final_path));
  out.commit();
  EXPECT_TRUE(out.is_committed());
  EXPECT_EQ(read_text(final_path), "complete");
  EXPECT_FALSE(fs::exists(out.temp_path()));
  EXPECT_EQ(dir.n_entries(), 1);
}

TEST(io_AtomicOutput, CommitReplacesAnExistingFileOnlyAtTheEnd) {
  ScratchDir dir;
  const std::string final_path = dir.file("out.h5");
  write_text(final_path, "old");
  AtomicOutput out(final_path);
  write_text(out.temp_path(), "new");
  EXPECT_EQ(read_text(final_path), "old");
  out.commit();
  EXPECT_EQ(read_text(final_path), "new");
}

TEST(io_AtomicOutput, DestructorWithoutCommitLeavesNoFileAndNoTemp) {
  ScratchDir dir;
  std::string temp;
  {
    AtomicOutput out(dir.file("out.h5"));
    temp = out.temp_path();
    write_text(temp, "half-writ");
    EXPECT_TRUE(fs::exists(temp));
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(dir.file("out.h5")));
  EXPECT_EQ(dir.n_entries(), 0);
}

TEST(io_AtomicOutput, InterruptedWriteKeepsTheOldFile) {
  ScratchDir dir;
  const std::string final_path = dir.file("out.h5");
  write_text(final_path, "old");
  EXPECT_THROW(
      {
        AtomicOutput out(final_path);
        write_text(out.temp_path(), "trunc");
        throw std::runtime_error("interrupted");
      },
      std::runtime_error);
  EXPECT_EQ(read_text(final_path), "old");
  EXPECT_EQ(dir.n_entries(), 1);
}

TEST(io_AtomicOutput, CommitWithoutTempFileThrows) {
  ScratchDir dir;
  AtomicOutput out(dir.file("out.h5"));
  const std::string msg = test::runtime_error_of([&] { out.commit(); });
  EXPECT_TRUE(test::contains(msg, "never written"));
  EXPECT_FALSE(out.is_committed());
}

TEST(io_AtomicOutput, CommitTwiceIsALogicError) {
  ScratchDir dir;
  AtomicOutput out(dir.file("out.h5"));
  write_text(out.temp_path(), "x");
  out.commit();
  EXPECT_THROW(out.commit(), std::logic_error);
  EXPECT_TRUE(fs::exists(dir.file("out.h5")));  // the committed file survives the destructor
}

TEST(io_AtomicOutput, MissingDirectoryIsReportedAtConstruction) {
  ScratchDir dir;
  const std::string msg =
      test::runtime_error_of([&] { AtomicOutput out(dir.file("no/such/dir/out.h5")); });
  EXPECT_TRUE(test::contains(msg, "does not exist"));
}

}  // namespace
}  // namespace phigamma
