// The `ferry` command line: one binary, one subcommand per task (see apps/cmd_*.cc).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include "apps/command_registry.h"
#include "common/errors.h"

#ifndef FERRY_VERSION
#define FERRY_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace ferry::app;
  CLI::App app{"Ferry: multi-agent motion planning and object transportation under LTL goals\n"
               "(Verginis & Dimarogonas, IFAC 2017), made measurable and checkable."};
  app.set_version_flag("--version", std::string("ferry ") + FERRY_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  auto commands = command_registry();
  std::stable_sort(commands.begin(), commands.end(),
                   [](const CommandInfo& a, const CommandInfo& b) { return a.order < b.order; });
  std::map<CLI::App*, std::function<int()>> actions;
  for (const CommandInfo& info : commands) {
    CLI::App* command = app.add_subcommand(info.name, info.description);
    actions[command] = info.setup(*command);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    app.exit(error);
    return kBadInput;
  }

  try {
    for (auto& [command, action] : actions) {
      if (command->parsed()) return action();
    }
  } catch (const ferry::InputError& error) {
    std::cerr << "ferry: error: " << error.what() << "\n";
    return kBadInput;
  }
  return kBadInput;
}
