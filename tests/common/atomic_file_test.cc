// Outputs appear whole or not at all.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/atomic_file.h"
#include "common/read_file.h"
#include "common/errors.h"
#include "common/output_ownership.h"
#include "support/scratch_folder.h"

namespace ferry {
namespace {
namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  std::size_t files_in_dir() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator())); }
  test::ScratchFolder scratch_;
  const fs::path& dir_ = scratch_.path();
};

TEST_F(AtomicFile, WritesAndReplacesItsOwnOutput) {
  const std::string first = std::string("# ") + kWrittenByFerry + "\nfirst\n";
  write_file_atomically(dir_ / "a.txt", first);
  write_file_atomically(dir_ / "a.txt", "second");
  EXPECT_EQ(read_input_file(dir_ / "a.txt", "test", kMiB), "second");
  EXPECT_EQ(files_in_dir(), 1u);  // no temporary left behind
}

TEST_F(AtomicFile, RefusesToReplaceAUsersFileAndLeavesItAsItWas) {
  std::ofstream(dir_ / "notes.txt") << "my notes";
  try {
    write_file_atomically(dir_ / "notes.txt", "output");
    FAIL() << "a file Ferry did not write was replaced";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("notes.txt: exists and is not a file Ferry wrote"), std::string::npos) << error.what();
  }
  EXPECT_EQ(read_input_file(dir_ / "notes.txt", "test", kMiB), "my notes");
  EXPECT_EQ(files_in_dir(), 1u);
}

TEST_F(AtomicFile, AFolderFerryOwnsHasItsFilesReplaced) {
  std::ofstream(dir_ / "summary.md") << "an earlier summary";
  write_file_atomically(dir_ / "summary.md", "the new one", Replace::kFileOfOwnedFolder);
  EXPECT_EQ(read_input_file(dir_ / "summary.md", "test", kMiB), "the new one");
}

TEST_F(AtomicFile, MissingFolderIsAnInputErrorAndWritesNothing) {
  EXPECT_THROW(write_file_atomically(dir_ / "no" / "a.txt", "x"), InputError);
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(AtomicFile, UncommittedTemporaryIsRemoved) {
  fs::path temporary;
  {
    AtomicOutputPath output(dir_ / "b.png");
    temporary = output.temporary();
    EXPECT_EQ(temporary.extension(), ".png");  // writers that detect the format by extension still work
    std::ofstream(temporary) << "half";
  }
  EXPECT_FALSE(fs::exists(temporary));
  EXPECT_FALSE(fs::exists(dir_ / "b.png"));
}

TEST_F(AtomicFile, CommitWithoutOutputFails) {
  AtomicOutputPath output(dir_ / "c.txt");
  EXPECT_THROW(output.commit(), InputError);
}

}  // namespace
}  // namespace ferry
