// `ferry`'s command-line parser (apps/command_line.h), in-process: every subcommand is declared, a
// usage error or a failed option check is exit 2 with a "ferry: error: CMD: --OPTION: ..." line, and
// nothing runs before the whole command line is accepted.
#include "apps/command_line.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "apps/command_registry.h"

namespace ferry::app {
namespace {

using ::testing::HasSubstr;

struct Parsed {
  int exit_code;
  std::string out, err;
};

// Parses `words` and, when the parse ended the run, returns its exit code; a real command is not run.
Parsed parse(std::vector<std::string> words, bool* got_command = nullptr) {
  words.insert(words.begin(), "ferry");
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  std::ostringstream out, err;
  const auto action = parse_command_line(static_cast<int>(argv.size()), argv.data(), out, err);
  const bool ended = !out.str().empty() || !err.str().empty();
  if (got_command) *got_command = !ended;
  return {ended ? action() : -1, out.str(), err.str()};
}

TEST(CommandLine, HelpListsEveryCommandAndExitsZero) {
  const Parsed help = parse({"--help"});
  EXPECT_EQ(help.exit_code, kSuccess);
  for (const char* command : {"check", "ltl", "plan", "simulate", "verify", "fit", "query", "run", "demo"})
    EXPECT_THAT(help.out, HasSubstr(command));
}

TEST(CommandLine, UsageErrorsNameTheCommandAndTheOption) {
  const Parsed unknown = parse({"check", "s.yaml", "--bogus"});
  EXPECT_EQ(unknown.exit_code, kBadInput);
  EXPECT_THAT(unknown.err, HasSubstr("ferry: error: check: The following argument was not expected: --bogus"));
  const Parsed beta = parse({"plan", "s.yaml", "--beta", "nan"});
  EXPECT_EQ(beta.exit_code, kBadInput);
  EXPECT_THAT(beta.err, HasSubstr("ferry: error: plan: --beta: must be a finite number from 0 to 1000000 (got 'nan')"));
  const Parsed slack = parse({"verify", "s.yaml", "t.csv", "--clearance-slack", "-inf"});
  EXPECT_THAT(slack.err, HasSubstr("ferry: error: verify: --clearance-slack: must be a finite number >= 0 (got '-inf')"));
}

TEST(CommandLine, AnAcceptedCommandLineReturnsTheCommandWithoutRunningIt) {
  bool got_command = false;
  parse({"check", "no_such_file.yaml"}, &got_command);
  EXPECT_TRUE(got_command);
}

}  // namespace
}  // namespace ferry::app
