#include "apps/command_line.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <map>
#include <string>

#include "apps/command_registry.h"

#ifndef FERRY_VERSION
#define FERRY_VERSION "unknown"
#endif

namespace ferry::app {

std::function<int()> parse_command_line(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"Ferry: multi-agent motion planning and object transportation under LTL goals\n"
               "(Verginis & Dimarogonas, IFAC 2017), made measurable and checkable."};
  app.set_version_flag("--version", std::string("ferry ") + FERRY_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  // Usage errors read like every other error: "ferry: error: SUBCOMMAND: --OPTION: what is wrong".
  app.failure_message([](const CLI::App* failed, const CLI::Error& error) {
    std::string where;
    for (const CLI::App* command : failed->get_subcommands()) where += command->get_name() + ": ";
    return "ferry: error: " + where + error.what() + "\nRun with --help for more information.\n";
  });

  auto commands = command_registry();
  std::stable_sort(commands.begin(), commands.end(),
                   [](const CommandInfo& a, const CommandInfo& b) { return a.order < b.order; });
  std::map<CLI::App*, std::function<int()>> actions;
  for (const CommandInfo& info : commands) {
    CLI::App* command = app.add_subcommand(info.name, info.description);
    actions[command] = info.setup(*command);
  }

  auto ends_with = [](int code) { return [code] { return code; }; };
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return ends_with(app.exit(help, out, err));
  } catch (const CLI::CallForAllHelp& help) {
    return ends_with(app.exit(help, out, err));
  } catch (const CLI::CallForVersion& version) {
    return ends_with(app.exit(version, out, err));
  } catch (const CLI::ParseError& error) {
    app.exit(error, out, err);
    return ends_with(kBadInput);
  }
  for (auto& [command, action] : actions) {
    if (command->parsed()) return action;  // the actions own their options (shared_ptr): they outlive `app`
  }
  return ends_with(kBadInput);
}

}  // namespace ferry::app
