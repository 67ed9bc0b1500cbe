#pragma once
// Each `ferry` subcommand lives in its own apps/cmd_*.cc and registers itself here with a static
// CommandRegistration, so that adding a command touches only its own file and apps/CMakeLists.txt.
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace ferry::app {

/// Process exit codes shared by every subcommand: 1 an expected bad outcome (a check, plan or
/// verification failed), 2 bad input or usage, 3 a bug in Ferry (an exception other than InputError).
enum ExitCode : int { kSuccess = 0, kCheckFailed = 1, kBadInput = 2, kInternalError = 3 };

/// Declares the subcommand's options on `command` and returns the action to run after parsing.
/// The action returns an ExitCode; it may throw ferry::InputError (reported as exit code 2).
using CommandSetup = std::function<std::function<int()>(CLI::App& command)>;

struct CommandInfo {
  std::string name;
  std::string description;
  int order;  // position in `ferry --help`
  CommandSetup setup;
};

/// All registered commands, in registration order.
std::vector<CommandInfo>& command_registry();

struct FullProgramCommand;

struct CommandRegistration {
  CommandRegistration(std::string name, std::string description, int order, CommandSetup setup);
  /// A command of `ferry-full` (apps/full_program.h), named and described by its table entry.
  CommandRegistration(const FullProgramCommand& command, CommandSetup setup);
};

}  // namespace ferry::app
