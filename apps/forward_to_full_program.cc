// The front program's side of apps/full_program.h: each command of kFullProgramCommands is declared
// with its name and description only, takes the rest of the command line unparsed (`--help`
// included: `ferry-full` knows the options) and, when chosen, execs `ferry-full` from the folder of
// the running executable with the same words.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/command_registry.h"
#include "apps/full_program.h"

namespace ferry::app {
namespace {

// Replaces this process with `ferry-full COMMAND ARGUMENTS...`; returns only by throwing, which
// run_guarded reports as an internal error (exit 3): a missing `ferry-full` is a broken build or
// installation, not bad input.
int exec_full_program(const std::string& command, const std::vector<std::string>& arguments) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot locate the running executable (/proc/self/exe): " + error.message());
  const std::filesystem::path full = self.parent_path() / "ferry-full";
  std::vector<std::string> words{"ferry", command};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  execv(full.c_str(), argv.data());
  throw std::runtime_error("cannot start " + full.string() + " for `ferry " + command + "`: " + std::strerror(errno));
}

const bool registered = [] {
  for (const FullProgramCommand& info : kFullProgramCommands) {
    const std::string name = info.name;
    CommandRegistration(info, [name](CLI::App& command) -> std::function<int()> {
      command.prefix_command();
      command.set_help_flag();
      auto arguments = std::make_shared<std::vector<std::string>>();
      command.callback([&command, arguments] { *arguments = command.remaining(); });
      return [name, arguments] { return exec_full_program(name, *arguments); };
    });
  }
  return true;
}();

}  // namespace
}  // namespace ferry::app
