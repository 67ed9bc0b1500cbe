// Output folders never lose a user's file: what may be written, replacement, locks, dead runs.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/input_files.h"
#include "common/output_folder.h"
#include "support/scratch_folder.h"

namespace ferry {
namespace {
namespace fs = std::filesystem;

std::set<std::string> entries(const fs::path& folder) {
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename().string());
  return names;
}

void put(const fs::path& path, const std::string& content) { std::ofstream(path, std::ios::binary) << content; }

// Not ferry::read_file: that records its file as an input, which no output folder may then hold.
std::string slurp(const fs::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
}

// One run: files a.txt and b.txt holding `content`.
void write_run(const fs::path& target, const std::string& content, bool force = false) {
  OutputFolder out(target, {"test", "s.yaml"}, force);
  write_file_atomically(out.file("a.txt"), content);
  write_file_atomically(out.file("b.txt"), content);
  out.commit();
}

long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

class OutputFolderTest : public ::testing::Test {
 protected:
  test::ScratchFolder scratch_;
  const fs::path& dir_ = scratch_.path();
  const fs::path target_ = dir_ / "run";
};

TEST_F(OutputFolderTest, NewFolderAppearsWholeWithItsManifest) {
  write_run(target_, "one");
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"run"}));  // no staging folder, no lock left
  EXPECT_EQ(entries(target_), (std::set<std::string>{"a.txt", "b.txt", kOutputManifestName}));
  const nlohmann::json manifest = nlohmann::json::parse(slurp(target_ / kOutputManifestName));
  EXPECT_EQ(manifest["command"], "test");
  EXPECT_EQ(manifest["scenario"], "s.yaml");
  EXPECT_TRUE(manifest["complete"].get<bool>());
  EXPECT_EQ(manifest["files"], nlohmann::json({"a.txt", "b.txt"}));
}

TEST_F(OutputFolderTest, ReplacesAFolderItWrote) {
  write_run(target_, "one");
  {
    OutputFolder out(target_, {"test", "s.yaml"}, false);
    write_file_atomically(out.file("c.txt"), "two");
    out.commit();
  }
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"run"}));
  EXPECT_EQ(entries(target_), (std::set<std::string>{"c.txt", kOutputManifestName}));  // the old run's files are gone
}

TEST_F(OutputFolderTest, EmptyFolderIsWritten) {
  fs::create_directory(target_);
  write_run(target_, "one");
  EXPECT_EQ(slurp(target_ / "a.txt"), "one");
}

TEST_F(OutputFolderTest, ExistingFileIsRefusedEvenWithForce) {
  put(target_, "my thesis");
  for (bool force : {false, true}) {
    EXPECT_THROW(OutputFolder(target_, {"test", "s.yaml"}, force), InputError);
    EXPECT_EQ(slurp(target_), "my thesis");
    EXPECT_EQ(entries(dir_), (std::set<std::string>{"run"}));  // no lock, no staging, no parent created
  }
}

TEST_F(OutputFolderTest, ForeignFolderIsRefusedWithoutForceAndKeptWithIt) {
  fs::create_directories(target_ / "chapter");
  put(target_ / "notes.txt", "mine");
  put(target_ / "chapter" / "one.tex", "also mine");
  try {
    OutputFolder out(target_, {"test", "s.yaml"}, false);
    FAIL() << "a folder with foreign files was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("notes.txt"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("--force"), std::string::npos) << error.what();
  }
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"run"}));
  write_run(target_, "one", /*force=*/true);
  EXPECT_EQ(slurp(target_ / "notes.txt"), "mine");
  EXPECT_EQ(slurp(target_ / "chapter" / "one.tex"), "also mine");
  EXPECT_EQ(slurp(target_ / "a.txt"), "one");
  // Ferry's manifest does not claim the user's files: replacing the run again still keeps them.
  write_run(target_, "two", /*force=*/true);
  EXPECT_EQ(slurp(target_ / "notes.txt"), "mine");
  EXPECT_EQ(slurp(target_ / "a.txt"), "two");
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"run"}));
}

TEST_F(OutputFolderTest, AFileAddedToARunFolderIsForeign) {
  write_run(target_, "one");
  put(target_ / "notes.txt", "mine");
  EXPECT_THROW(write_run(target_, "two"), InputError);
  EXPECT_EQ(slurp(target_ / "a.txt"), "one");
  write_run(target_, "two", /*force=*/true);
  EXPECT_EQ(slurp(target_ / "notes.txt"), "mine");
}

TEST_F(OutputFolderTest, AForeignFileWithTheNameOfAnOutputIsKeptAside) {
  fs::create_directory(target_);
  put(target_ / "a.txt", "my a.txt");
  write_run(target_, "one", /*force=*/true);
  EXPECT_EQ(slurp(target_ / "a.txt"), "one");
  const fs::path kept = dir_ / (".run.kept-" + std::to_string(::getpid()));
  ASSERT_TRUE(fs::exists(kept));
  EXPECT_EQ(slurp(kept / "a.txt"), "my a.txt");
}

TEST_F(OutputFolderTest, CurrentFolderAndItsParentsAreRefused) {
  fs::create_directories(dir_ / "work");
  put(dir_ / "work" / "scenario.yaml", "x");
  const fs::path previous = fs::current_path();
  fs::current_path(dir_ / "work");
  for (const char* target : {".", "..", "./", "../work"}) {
    EXPECT_THROW(OutputFolder(target, {"test", "s.yaml"}, true), InputError) << target;
  }
  fs::current_path(previous);
  EXPECT_EQ(entries(dir_ / "work"), (std::set<std::string>{"scenario.yaml"}));
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"work"}));
}

TEST_F(OutputFolderTest, AFolderHoldingAnInputIsRefused) {
  fs::create_directories(dir_ / "in");
  put(dir_ / "in" / "s.yaml", "x");
  note_input_file(dir_ / "in" / "s.yaml");
  EXPECT_THROW(OutputFolder(dir_ / "in", {"test", "s.yaml"}, true), InputError);
  EXPECT_THROW(OutputFolder(dir_, {"test", "s.yaml"}, true), InputError);
  EXPECT_THROW(write_file_atomically(dir_ / "in" / "s.yaml", "overwritten"), InputError);
  EXPECT_EQ(slurp(dir_ / "in" / "s.yaml"), "x");
}

TEST_F(OutputFolderTest, ASymbolicLinkIsRefused) {
  fs::create_directory(dir_ / "real");
  fs::create_directory_symlink(dir_ / "real", target_);
  EXPECT_THROW(OutputFolder(target_, {"test", "s.yaml"}, true), InputError);
}

TEST_F(OutputFolderTest, AnUncommittedRunLeavesTheOldFolderAsItWas) {
  write_run(target_, "one");
  {
    OutputFolder out(target_, {"test", "s.yaml"}, false);
    write_file_atomically(out.file("a.txt"), "two");
  }
  EXPECT_EQ(slurp(target_ / "a.txt"), "one");
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"run"}));
}

TEST_F(OutputFolderTest, ASecondWriterIsRefusedWhileTheFirstHoldsTheLock) {
  OutputFolder first(target_, {"test", "s.yaml"}, false);
  try {
    OutputFolder second(target_, {"test", "s.yaml"}, false);
    FAIL() << "two writers of one folder";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("pid " + std::to_string(::getpid())), std::string::npos) << error.what();
  }
}

TEST_F(OutputFolderTest, WhatADeadRunLeftIsCleanedUpAndForeignFilesAreKept) {
  write_run(target_, "one");
  const std::string pid = std::to_string(dead_pid());
  const fs::path staging = dir_ / (".run.partial-" + pid);
  fs::create_directory(staging);
  put(staging / kOutputManifestName, R"({"ferry_output_folder": 1, "complete": false, "files": ["a.txt"]})");
  put(staging / "a.txt", "half");
  put(staging / ".~b.123.0.txt", "temporary");
  const fs::path other = dir_ / (".run.partial-" + std::to_string(dead_pid()));
  fs::create_directory(other);
  put(other / "mine.txt", "not Ferry's");
  // Killed while writing its first manifest: only that write's temporary is there.
  const fs::path unborn = dir_ / (".run.partial-" + std::to_string(dead_pid()));
  fs::create_directory(unborn);
  put(unborn / ".~.ferry-run.77.0.json", "{\"ferry_output");
  write_run(target_, "two");
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_FALSE(fs::exists(other));
  EXPECT_FALSE(fs::exists(unborn));
  EXPECT_FALSE(fs::exists(target_ / ".~.ferry-run.77.0.json"));  // Ferry's temporary, not moved in as the user's
  EXPECT_EQ(slurp(target_ / "mine.txt"), "not Ferry's");  // moved into the run folder, not deleted
}

TEST_F(OutputFolderTest, ACompleteFolderSwappedOutByADeadRunIsPutBack) {
  // The two-rename fallback killed between its renames: the old folder aside, no target.
  write_run(target_, "one");
  const fs::path aside = dir_ / (".run.replaced-" + std::to_string(dead_pid()));
  fs::rename(target_, aside);
  {
    OutputFolder out(target_, {"test", "s.yaml"}, false);
    EXPECT_EQ(slurp(target_ / "a.txt"), "one");  // back in place before the new run starts
  }
  EXPECT_EQ(slurp(target_ / "a.txt"), "one");
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"run"}));
}

// A writer killed at a random instant, again and again: the target is always absent (before the
// first commit) or one whole run, and the next run cleans up what the killed one left.
TEST_F(OutputFolderTest, KilledAtAnyInstantTheTargetIsWhole) {
  std::mt19937_64 random(20261217);
  std::uniform_int_distribution<int> delay_us(0, 4000);
  bool committed_once = false;
  for (int trial = 0; trial < 40; ++trial) {
    const pid_t child = ::fork();
    if (child == 0) {
      for (int generation = 0;; ++generation) {
        try {
          write_run(target_, "generation " + std::to_string(generation));
        } catch (const InputError&) {
          ::_exit(3);
        }
      }
    }
    ::usleep(static_cast<useconds_t>(delay_us(random)));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself with status " << status;
    if (!fs::exists(target_)) {
      EXPECT_FALSE(committed_once) << "trial " << trial << ": a committed run disappeared";
      continue;
    }
    committed_once = true;
    EXPECT_EQ(entries(target_), (std::set<std::string>{"a.txt", "b.txt", kOutputManifestName})) << "trial " << trial;
    EXPECT_EQ(slurp(target_ / "a.txt"), slurp(target_ / "b.txt")) << "trial " << trial << ": a mixed folder";
  }
  write_run(target_, "last");
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"run"}));
  EXPECT_EQ(slurp(target_ / "a.txt"), "last");
}

}  // namespace
}  // namespace ferry
