#pragma once
// `ferry`'s command line: every registered subcommand (apps/cmd_*.cc) with its options, parsed by
// CLI11. Separate from main() so that the parser can be tested without running any command.
#include <functional>
#include <ostream>

namespace ferry::app {

/// Parses `argv` (argv[0] is the program name). Returns the chosen subcommand's action, not yet run.
/// When the parse itself ends the run (--help, --version, a usage error or an option that fails its
/// check) it prints to `out` or `err` and returns an action that only returns the exit code (0, or
/// kBadInput).
std::function<int()> parse_command_line(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace ferry::app
