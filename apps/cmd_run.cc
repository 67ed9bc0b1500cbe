// `ferry run SCENARIO [--cycles C] [-o OUTDIR]`: the whole loop, plan → simulate → verify → figures.
#include <CLI/CLI.hpp>

#include <iostream>

#include "apps/command_registry.h"
#include "apps/full_program.h"
#include "apps/run_figures.h"
#include "common/progress.h"
#include "ltl/planning/planner.h"
#include "pipeline/number_text.h"
#include "pipeline/pipeline.h"
#include "verify/verifier.h"

#include <nlohmann/json.hpp>

namespace ferry::app {
namespace {

const CommandRegistration registration{
    full_program_command("run"),
    [](CLI::App& command) -> std::function<int()> {
      auto scenario = std::make_shared<std::string>();
      auto options = std::make_shared<pipeline::Options>();
      auto folder = std::make_shared<pipeline::FolderOptions>();
      auto output = std::make_shared<std::string>();
      auto automaton = std::make_shared<std::string>();
      auto quiet = std::make_shared<bool>(false);
      auto as_json = std::make_shared<bool>(false);
      auto no_figures = std::make_shared<bool>(false);
      auto no_video = std::make_shared<bool>(false);
      command.add_option("SCENARIO", *scenario, "scenario YAML file (docs/scenario.md)")->required();
      command.add_option("--cycles", options->cycles, "executions of the plan's suffix after its prefix (default 2, from 1 to 1000)");
      command.add_option("--automaton", *automaton,
                         "plan against this Buchi automaton (HOA v1, e.g. from Spot) instead of the tasks");
      command.add_option("-o,--output", *output,
                         "output folder (default out/<scenario name>): a new or empty folder, or one an earlier run wrote, "
                         "which is replaced");
      command.add_flag("--force", folder->force,
                       "also write into a folder holding other files; they are kept, never deleted (docs/formats.md)");
      command.add_flag("--quiet", *quiet, "no progress display");
      command.add_flag("--json", *as_json, "machine-readable output: one JSON object per progress line and a summary");
      command.add_flag("--no-figures", *no_figures, "skip figures and video");
      command.add_flag("--no-video", *no_video, "skip the video");
      command.footer(
          "Plans from the agents' and objects' LTL tasks (or takes the scenario's explicit rounds), runs the\n"
          "plan's prefix and then its suffix C times as synchronized rounds in the Bullet simulation under the\n"
          "navigation-function controller (grasps and releases included), verifies every round in strict\n"
          "mode, and writes into OUTDIR: plan.json, ts.dot, trajectory.csv (+ .json sidecar), verify.json,\n"
          "figures (fig2_round<k>.png, fig3.png, fig4.png, timeseries.png), video.mp4, timing.json and\n"
          "report.md. A round that ends stuck, in collision or by timeout stops the run; what was produced\n"
          "so far is written and the report says failed. The folder appears only when complete, in one atomic\n"
          "swap; Ferry refuses an existing file, the current folder or one above it, a folder holding an input\n"
          "of the run, and (without --force) a folder with files it did not write; a second run into the same\n"
          "folder while one is writing it is refused.\n"
          "Exit status: 0 every round reached and verified, 1 a round failed, verification failed or the\n"
          "tasks are unsatisfiable, 2 bad input (nothing is written).");
      return [=]() {
        folder->output_dir = *output;
        options->automaton = *automaton;
        ProgressDisplay display(progress_mode(*quiet, *as_json));
        options->progress = display.line_callback();
        options->progress_update = display.counter_callback();
        const std::unique_ptr<pipeline::FigureDrawer> figures = *no_figures ? nullptr : run_figure_drawer(!*no_video);
        std::filesystem::path output_dir;
        const pipeline::Report report = pipeline::run_scenario_file(*scenario, *options, *folder, figures.get(), output_dir);
        if (*as_json) {
          std::cout << pipeline::summary_json(report, output_dir) << std::endl;
        } else {
          // Without a plan, the planner's status says why: unsatisfiable, or its budget reached before it could decide.
          const bool planned = report.status != pipeline::RunStatus::kUnsatisfiable;
          std::cout << report.scenario << ": " << (planned ? pipeline::status_name(report.status) : ltl::status_name(report.plan_status))
                    << (report.failure.empty() ? "" : " — " + report.failure) << "\n"
                    << "  " << report.rounds_reached << " of " << report.rounds_planned << " rounds reached, verification: "
                    << (report.verification_run ? verify::verdict_name(report.verdict) : "not run") << ", wall "
                    << pipeline::fixed(report.wall.total, 1) << " s\n"
                    << "  report: " << (output_dir / "report.md").string() << "\n";
        }
        return report.status == pipeline::RunStatus::kPass ? kSuccess : kCheckFailed;
      };
    }};

}  // namespace
}  // namespace ferry::app
