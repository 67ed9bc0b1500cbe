// The front program `ferry` and `ferry-full` (apps/full_program.h): the front program lists every
// command, hands the full program's commands over with their words unchanged (their help is the full
// program's), and without `ferry-full` beside it says so as an internal error (exit 3).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support.h"

namespace ferry::test {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(TwoPrograms, HelpListsTheFullProgramsCommands) {
  const ScratchFolder scratch("two_programs_help");
  const ProcessResult help = run_ferry({"--help"}, scratch.path());
  EXPECT_EQ(help.exit_code, 0);
  for (const char* command : {"check", "plan", "ltl", "run", "demo"}) EXPECT_THAT(help.out, HasSubstr(command));
}

TEST(TwoPrograms, AFullProgramCommandGetsItsWordsUnchanged) {
  const ScratchFolder scratch("two_programs_forward");
  const ProcessResult help = run_ferry({"run", "--help"}, scratch.path());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("--cycles"));  // an option only `ferry-full` declares
  const ProcessResult bad = run_ferry({"run", "missing.yaml", "--cycles", "0"}, scratch.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--cycles must be from 1 to 1000 (got 0)"));
  EXPECT_TRUE(fs::is_empty(scratch.path()));
}

TEST(TwoPrograms, WithoutTheFullProgramItIsAnInternalError) {
  const ScratchFolder scratch("two_programs_alone");
  const fs::path alone = scratch.path() / "ferry";
  fs::copy_file(FERRY_BINARY, alone);
  const std::string command = alone.string() + " run x.yaml > " + (scratch.path() / "out.txt").string() + " 2> " +
                              (scratch.path() / "err.txt").string();
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  const std::string err = slurp(scratch.path() / "err.txt");
  EXPECT_THAT(err, HasSubstr("ferry: internal error: cannot start " + (scratch.path() / "ferry-full").string()));
  EXPECT_THAT(slurp(scratch.path() / "out.txt"), Not(HasSubstr("Usage")));
}

}  // namespace
}  // namespace ferry::test
