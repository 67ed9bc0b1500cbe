#include "apps/full_program.h"

#include <stdexcept>
#include <string>

namespace ferry::app {

const FullProgramCommand& full_program_command(std::string_view name) {
  for (const FullProgramCommand& command : kFullProgramCommands) {
    if (name == command.name) return command;
  }
  throw std::logic_error("apps/full_program.h lists no command '" + std::string(name) + "'");
}

}  // namespace ferry::app
