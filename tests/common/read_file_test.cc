// The one bounded reader: regular files up to a limit; folders, devices, FIFOs and oversized files
// are refused with the path, the problem and where the path came from.
#include "common/read_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "common/errors.h"
#include "support/scratch_folder.h"

namespace ferry {
namespace {
namespace fs = std::filesystem;

std::string error_of(const fs::path& path, std::uintmax_t max_bytes) {
  try {
    read_input_file(path, "--plan", max_bytes);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(ReadInputFile, ReadsARegularFileUpToTheLimit) {
  test::ScratchFolder folder;
  std::ofstream(folder / "ten.txt") << "0123456789";
  EXPECT_EQ(read_input_file(folder / "ten.txt", "--plan", 10), "0123456789");
  EXPECT_EQ(error_of(folder / "ten.txt", 9), (folder / "ten.txt").string() + ": is larger than 9 bytes (the limit for this input) (--plan)");
}

TEST(ReadInputFile, NamesEachKindOfNonFile) {
  test::ScratchFolder folder;
  EXPECT_EQ(error_of(folder / "missing.json", kMiB), (folder / "missing.json").string() + ": file not found (--plan)");
  EXPECT_EQ(error_of(folder.path(), kMiB), folder.path().string() + ": is a folder, expected a file (--plan)");
  EXPECT_EQ(error_of("/dev/zero", kMiB), "/dev/zero: is not a regular file (a device, FIFO or socket) (--plan)");
  ASSERT_EQ(::mkfifo((folder / "fifo").c_str(), 0600), 0);
  // Refused before it is opened: opening a FIFO nobody writes to would block forever.
  EXPECT_EQ(error_of(folder / "fifo", kMiB), (folder / "fifo").string() + ": is not a regular file (a device, FIFO or socket) (--plan)");
}

TEST(ReadInputFile, ProblemWithoutThrowing) {
  test::ScratchFolder folder;
  std::ofstream(folder / "a.yaml") << "x";
  EXPECT_EQ(input_file_problem(folder / "a.yaml", kMiB), "");
  EXPECT_EQ(input_file_problem(folder.path(), kMiB), "is a folder, expected a file");
}

}  // namespace
}  // namespace ferry
