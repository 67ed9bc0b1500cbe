// The `ferry` command line: one binary, one subcommand per task (see apps/cmd_*.cc).
#include <iostream>
#include <string>
#include <vector>

#include "apps/command_line.h"
#include "apps/guarded_main.h"

int main(int argc, char** argv) {
  using namespace ferry::app;
  const std::vector<std::string> command_line(argv, argv + argc);
  return run_guarded([&] { return parse_command_line(argc, argv, std::cout, std::cerr)(); }, command_line, std::cerr);
}
