// `ferry demo`: both of the paper's Sec. 5 experiments, then the cooperative transport beyond the paper,
// end to end, with a summary table.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "apps/command_registry.h"
#include "apps/full_program.h"
#include "apps/run_figures.h"
#include "pipeline/pipeline.h"

namespace ferry::app {
namespace {
namespace fs = std::filesystem;

const CommandRegistration registration{
    full_program_command("demo"),
    [](CLI::App& command) -> std::function<int()> {
      auto output = std::make_shared<std::string>("out");
      auto quiet = std::make_shared<bool>(false);
      auto force = std::make_shared<bool>(false);
      command.add_option("-o,--output", *output, "folder for the three runs (default out/)");
      command.add_flag("--force", *force, "as in `ferry run`: also write run folders holding other files (they are kept)");
      command.add_flag("--quiet", *quiet, "no progress display");
      command.footer(
          "Runs assets/scenarios/paper_sec5_transitions.yaml (a1 transports o1 pi1->pi2 while a2 goes pi2->pi1\n"
          "and a3 pi3->pi4: Fig. 2) and assets/scenarios/paper_sec5_ltl.yaml (the LTL tasks of Figs. 3-4,\n"
          "two cycles of the plan's suffix), then assets/scenarios/coop_transport.yaml (beyond the paper: a1\n"
          "and a2 carry a bar together between two bays while a3 shuttles a cube, two cycles) with `ferry run`,\n"
          "each into <output>/<scenario name>/, then prints a table: plan size, rounds, all verified?, minimum\n"
          "clearance, wall time.\n"
          "Exit status 0 only if every round of all three reached its goals and passed strict verification.");
      return [=]() {
        const fs::path scenarios = fs::path(FERRY_ASSETS_DIR) / "scenarios";
        const std::unique_ptr<pipeline::FigureDrawer> figures = run_figure_drawer(true);
        std::vector<pipeline::Report> reports;
        for (const char* file : {"paper_sec5_transitions.yaml", "paper_sec5_ltl.yaml", "coop_transport.yaml"}) {
          pipeline::Options options;
          options.cycles = 2;
          const std::string name = fs::path(file).stem().string();
          if (!*quiet) options.progress = [name](const std::string& line) { std::cout << "[" << name << "] " << line << std::endl; };
          pipeline::FolderOptions folder;
          folder.force = *force;
          folder.output_dir = fs::path(*output) / fs::path(file).stem();
          fs::path output_dir;
          reports.push_back(pipeline::run_scenario_file(scenarios / file, options, folder, figures.get(), output_dir));
        }
        bool all_pass = true;
        std::printf("\n%-24s %10s %8s %10s %16s %10s  %s\n", "scenario", "plan size", "rounds", "verified", "min clearance/m", "wall/s", "status");
        for (const pipeline::Report& r : reports) {
          std::printf("%-24s %10d %4d/%-3d %10s %16.4f %10.1f  %s\n", r.scenario.c_str(), r.plan_states, r.rounds_reached,
                      r.rounds_planned, r.verified ? "yes" : "no", r.min_body_clearance, r.wall.total, pipeline::status_name(r.status));
          if (!r.failure.empty()) std::printf("    %s\n", r.failure.c_str());
          all_pass = all_pass && r.status == pipeline::RunStatus::kPass;
        }
        std::printf("\nreports: %s/*/report.md\n", output->c_str());
        return all_pass ? kSuccess : kCheckFailed;
      };
    }};

}  // namespace
}  // namespace ferry::app
