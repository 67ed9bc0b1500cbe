// The outermost error boundary of `ferry` (apps/guarded_main.h): bad input exits 2, any other
// exception exits 3 with "internal error" and the command line that reproduces it.
#include "apps/guarded_main.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "apps/command_registry.h"
#include "common/errors.h"
#include "common/progress.h"

namespace ferry::app {
namespace {

const std::vector<std::string> kCommandLine = {"ferry", "plan", "my scenario.yaml", "--beta", "0.5"};

TEST(GuardedMain, ReturnsTheCommandsOwnExitCode) {
  std::ostringstream err;
  EXPECT_EQ(run_guarded([] { return kCheckFailed; }, kCommandLine, err), kCheckFailed);
  EXPECT_EQ(err.str(), "");
}

TEST(GuardedMain, InputErrorIsBadInput) {
  std::ostringstream err;
  const int code = run_guarded([]() -> int { throw InputError("s.yaml: regions: missing"); }, kCommandLine, err);
  EXPECT_EQ(code, kBadInput);
  EXPECT_EQ(err.str(), "ferry: error: s.yaml: regions: missing\n");
}

TEST(GuardedMain, AnErrorPrintedWhileAProgressCounterIsShownStartsOnANewLine) {
  std::ostringstream out, err;
  ProgressDisplay display(ProgressMode::kTerminal, out);
  const int code = run_guarded(
      [&]() -> int {
        display.counter("plan: exploring the transition system, 10 states discovered");
        throw InputError("s.yaml: regions: missing");
      },
      kCommandLine, err);
  EXPECT_EQ(code, kBadInput);
  EXPECT_EQ(out.str(), "\r\x1b[Kplan: exploring the transition system, 10 states discovered\n");
  EXPECT_EQ(err.str(), "ferry: error: s.yaml: regions: missing\n");
}

TEST(GuardedMain, AnyOtherExceptionIsAnInternalErrorWithTheCommandToReproduce) {
  std::ostringstream err;
  const int code = run_guarded([]() -> int { throw std::out_of_range("vector::at"); }, kCommandLine, err);
  EXPECT_EQ(code, kInternalError);
  EXPECT_EQ(code, 3);
  const std::string text = err.str();
  EXPECT_EQ(text.substr(0, text.find('\n')), "ferry: internal error: vector::at");
  EXPECT_NE(text.find("\n  ferry plan 'my scenario.yaml' --beta 0.5\n"), std::string::npos) << text;
}

TEST(GuardedMain, OutOfMemoryAndNonStandardExceptionsAreInternalErrors) {
  std::ostringstream err;
  EXPECT_EQ(run_guarded([]() -> int { throw std::bad_alloc(); }, kCommandLine, err), kInternalError);
  EXPECT_EQ(err.str().rfind("ferry: internal error: out of memory (std::bad_alloc)\n", 0), 0u) << err.str();
  std::ostringstream err2;
  EXPECT_EQ(run_guarded([]() -> int { throw 42; }, kCommandLine, err2), kInternalError);
  EXPECT_EQ(err2.str().rfind("ferry: internal error: an exception that is not a std::exception\n", 0), 0u);
}

TEST(GuardedMain, ShellQuotingKeepsEveryWordIntact) {
  EXPECT_EQ(shell_quoted({"ferry", "check", "a/b-c_d.yaml", "--x=1"}), "ferry check a/b-c_d.yaml --x=1");
  EXPECT_EQ(shell_quoted({"ferry", "ltl", "G F (a & b)"}), "ferry ltl 'G F (a & b)'");
  EXPECT_EQ(shell_quoted({"it's", ""}), "'it'\\''s' ''");
  EXPECT_EQ(shell_quoted({"$HOME", "a\nb"}), "'$HOME' 'a\nb'");
}

}  // namespace
}  // namespace ferry::app
