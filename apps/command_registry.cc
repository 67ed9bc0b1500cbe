#include "apps/command_registry.h"

#include "apps/full_program.h"

namespace ferry::app {

std::vector<CommandInfo>& command_registry() {
  static std::vector<CommandInfo> registry;
  return registry;
}

CommandRegistration::CommandRegistration(std::string name, std::string description, int order,
                                         CommandSetup setup) {
  command_registry().push_back({std::move(name), std::move(description), order, std::move(setup)});
}

CommandRegistration::CommandRegistration(const FullProgramCommand& command, CommandSetup setup)
    : CommandRegistration(command.name, command.description, command.order, std::move(setup)) {}

}  // namespace ferry::app
