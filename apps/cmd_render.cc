// `ferry render`: the paper's figures (Figs. 2–4), time series and videos from a scenario, a
// trajectory and a plan (docs/figures.md).
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <optional>
#include <regex>

#include "apps/command_registry.h"
#include "apps/full_program.h"
#include "apps/option_checks.h"
#include "common/count_text.h"
#include "common/echoed.h"
#include "common/errors.h"
#include "ltl/planning/transition_system.h"
#include "planning_bridge/plan_problem.h"
#include "scenario/scenario.h"
#include "scenario/trajectory.h"
#include "viz/figures.h"
#include "viz/image.h"
#include "viz/renderer.h"
#include "viz/ts_graph.h"

namespace ferry::app {
namespace {

struct RenderArguments {
  std::string scenario_file, trajectory_file, plan_file, dot_file, figure, output, video, size = "1280x720",
      codec = "avc1";
  std::vector<int> rounds;
  double fps = 30, speed = 1;
  int supersample = 2;
  bool ellipsoids = false, base_paths = false, perspective_video = false;
};

void parse_size(const std::string& text, viz::FigureOptions& options) {
  std::smatch match;
  require_input(std::regex_match(text, match, std::regex(R"((\d{2,5})x(\d{2,5}))")),
                "--size must be WIDTHxHEIGHT in pixels, e.g. 1280x720 (got '" + echoed(text) + "')");
  options.width = std::stoi(match[1]);
  options.height = std::stoi(match[2]);
  require_input(options.width >= 64 && options.width <= 8192 && options.height >= 64 && options.height <= 8192,
                "--size must be within 64…8192 pixels per side (got '" + echoed(text) + "')");
}

// Fig. 4's default: the first two rounds in which somebody moves (goto or transport).
std::vector<int> default_snapshot_rounds(const scenario::Scenario& s, const scenario::Trajectory& trajectory) {
  std::vector<int> chosen;
  for (int round : viz::rounds_in(trajectory)) {
    const scenario::Round* actions = viz::round_actions(s, trajectory, round);
    if (actions && has_motion(*actions)) chosen.push_back(round);
    if (chosen.size() == 2) break;
  }
  if (chosen.empty()) chosen.push_back(viz::rounds_in(trajectory).front());
  return chosen;
}

void print_graph_summary(const std::string& output, const viz::TsGraphSummary& summary) {
  const auto count = [](int n) { return grouped(static_cast<std::uint64_t>(n)); };
  std::cout << "wrote " << output << ": " << count(summary.states) << " states (" << count(summary.unreachable_states)
            << " unreachable), " << count(summary.transitions) << " transitions, plan prefix " << count(summary.prefix_states)
            << " and cycle " << count(summary.cycle_states) << " states marked\n";
}

// Fig. 3: the transition system from --dot, or else the scenario's reachable TS, with the plan marked;
// a TS too large for Graphviz (viz::drawable_whole) gives the plan's neighbourhood, as `ferry run` does.
void render_fig3(const RenderArguments& args) {
  const std::string output = args.output.empty() ? "fig3.png" : args.output;
  if (!args.dot_file.empty()) {
    print_graph_summary(output, viz::render_transition_system(args.dot_file, args.plan_file, output));
    return;
  }
  const scenario::Scenario s = scenario::load_scenario(args.scenario_file);
  std::optional<ltl::PlanDocument> plan;
  if (!args.plan_file.empty()) {
    plan = ltl::read_plan_json(args.plan_file);
    planning_bridge::require_plan_matches(s, *plan, args.plan_file);
  }
  const ltl::PlanningProblem problem = planning_bridge::planning_problem_from(s);
  ltl::TsCounts counts;
  try {
    counts = ltl::transition_system_for(problem).counts();
  } catch (const ltl::BudgetExceeded& exceeded) {
    throw InputError(args.scenario_file + ": the transition system is too large to explore for Fig. 3 (" + exceeded.what() + ")");
  }
  if (viz::drawable_whole(counts)) {
    const std::string dot = ltl::transition_system_dot(problem, plan ? &plan->plan : nullptr);
    print_graph_summary(output, viz::render_transition_system_text(dot, "the transition system of " + args.scenario_file, args.plan_file, output));
    return;
  }
  require_input(plan && plan->plan.status == ltl::PlanStatus::kSatisfied,
                args.scenario_file + ": the transition system has " + grouped(counts.reachable) + " reachable states and " +
                    grouped(counts.transitions) + " transitions, more than Graphviz draws readably (" +
                    grouped(viz::kMaxDrawnStates) + " states, " + grouped(viz::kMaxDrawnEdges) +
                    " transitions): give --plan PLAN.json (a satisfied plan from `ferry plan`) to draw the plan's neighbourhood");
  const viz::NeighbourhoodSummary n = viz::render_plan_neighbourhood(problem, plan->plan, output);
  std::cout << "wrote " << output << ": the plan's neighbourhood, " << grouped(static_cast<std::uint64_t>(n.plan_states)) << " plan states and "
            << grouped(static_cast<std::uint64_t>(n.successors_drawn)) << " of their direct successors (" << grouped(n.successors_left_out)
            << " rounds from plan states not drawn); the TS has " << grouped(n.reachable) << " reachable states and " << grouped(n.transitions)
            << " transitions, too many to draw whole\n";
}

int run_render(const RenderArguments& args) {
  require_input(!args.figure.empty() || !args.video.empty(), "render: give --figure, --video or both");
  viz::FigureOptions options;
  parse_size(args.size, options);
  options.supersample = args.supersample;
  options.ellipsoids = args.ellipsoids;
  options.base_paths = args.base_paths;

  // Everything but Fig. 3 draws a trajectory. It is read, and the video opened (which checks every
  // video option), before any file is written: a failing command leaves nothing behind.
  std::optional<scenario::Scenario> s;
  std::optional<scenario::Trajectory> trajectory;
  if (args.figure != "fig3" || !args.video.empty()) {
    s = scenario::load_scenario(args.scenario_file);
    require_input(!args.trajectory_file.empty(), "render: --figure " + (args.figure.empty() ? "--video" : args.figure) +
                                                     " needs a TRAJECTORY.csv (written by `ferry simulate`)");
    trajectory = scenario::read_trajectory(args.trajectory_file, *s);
    require_input(!trajectory->samples.empty(), args.trajectory_file + ": the trajectory has no samples");
  }
  std::optional<viz::TrajectoryVideo> video;
  if (!args.video.empty()) {
    viz::VideoOptions video_options;
    video_options.fps = args.fps;
    video_options.speed = args.speed;
    video_options.codec = args.codec;
    video_options.top_down = !args.perspective_video;
    if (args.rounds.size() == 1) video_options.round = args.rounds.front();
    video.emplace(args.video, *s, *trajectory, options, video_options);
  }

  if (args.figure == "fig3") {
    render_fig3(args);
  } else if (!args.figure.empty()) {
    const std::string output = args.output.empty() ? args.figure + ".png" : args.output;
    viz::Image image;
    if (args.figure == "fig2") {
      image = viz::render_round_paths(*s, *trajectory, args.rounds.empty() ? 0 : args.rounds.front(), options);
    } else if (args.figure == "fig4") {
      image = viz::render_round_snapshots(
          *s, *trajectory, args.rounds.empty() ? default_snapshot_rounds(*s, *trajectory) : args.rounds, options);
    } else {
      image = viz::render_timeseries(*s, *trajectory, options);
    }
    viz::write_image(output, image);
    std::cout << "wrote " << output << " (" << image.width << "x" << image.height << ")\n";
  }
  if (video) {
    const viz::VideoReport report = video->write();
    std::cout << "wrote " << args.video << ": " << grouped(static_cast<std::uint64_t>(report.frames)) << " frames, " << report.duration << " s, codec "
              << report.codec << "\n";
  }
  return kSuccess;
}

const CommandRegistration registration{
    full_program_command("render"),
    [](CLI::App& command) -> std::function<int()> {
      auto args = std::make_shared<RenderArguments>();
      command.add_option("SCENARIO", args->scenario_file, "Scenario YAML (docs/scenario.md)")->required();
      command.add_option("TRAJECTORY", args->trajectory_file, "Trajectory CSV from `ferry simulate` (docs/formats.md)");
      command.add_option("--figure", args->figure,
                         "fig2: paths of one round, top-down (Fig. 2); fig3: the transition system (Fig. 3);\n"
                         "fig4: start/middle/end snapshots of rounds (Fig. 4); timeseries: phi, V, clearance")
          ->check(CLI::IsMember({"fig2", "fig3", "fig4", "timeseries"}));
      command.add_option("-o,--output", args->output, "Image file (.png; fig3 also .svg). Default: <figure>.png");
      command.add_option("--round", args->rounds,
                         "Round index (fig2: the round, default 0; fig4: repeat for several rows, default the first\n"
                         "two rounds with motion; --video: only this round)");
      command.add_option("--plan", args->plan_file,
                         "fig3: plan.json (`ferry plan`) whose states and rounds are marked; the graph must agree\n"
                         "with its TS counts. Beyond Graphviz's limits (100 states, 150 transitions) the plan's\n"
                         "neighbourhood is drawn instead, which needs this plan");
      command.add_option("--dot", args->dot_file,
                         "fig3: draw this DOT file (`ferry plan --dot`) instead of the scenario's reachable TS");
      command.add_option("--video", args->video, "Also write an animation of the trajectory (.mp4)");
      command.add_option("--fps", args->fps, "Video frames per second, at most 240")
          ->capture_default_str()
          ->check(finite_number(0, Bound::kExcluded, 240));
      command.add_option("--speed", args->speed, "Video playback speed (trajectory seconds per second)")
          ->capture_default_str()
          ->check(finite_number(0, Bound::kExcluded));
      command.add_option("--codec", args->codec, "Video FourCC: avc1 (H.264, falls back to mp4v), mp4v, MJPG")
          ->capture_default_str();
      command.add_flag("--perspective-video", args->perspective_video, "Video from the perspective preset, not top-down");
      command.add_flag("--ellipsoids", args->ellipsoids, "Draw bodies as their ellipsoid unions instead of their meshes");
      command.add_flag("--base-paths", args->base_paths, "Trace the agents' bases instead of their end-effectors");
      command.add_option("--size", args->size, "Image and video size WIDTHxHEIGHT")->capture_default_str();
      command.add_option("--supersample", args->supersample, "Anti-aliasing factor 1-4")
          ->capture_default_str()
          ->check(CLI::Range(1, 4));
      command.footer("Rendering is headless (EGL surfaceless, Mesa llvmpipe): no display or GPU is needed.\n"
                     "Examples (docs/figures.md):\n"
                     "  ferry render assets/scenarios/paper_sec5_transitions.yaml run.csv --figure fig2 -o fig2.png\n"
                     "  ferry render assets/scenarios/paper_sec5_ltl.yaml --plan plan.json --figure fig3 -o fig3.svg\n"
                     "  ferry render S.yaml run.csv --figure timeseries --video run.mp4 --fps 30\n"
                     "Exit code 0 on success, 1 when headless rendering cannot start, 2 on bad input.");
      return [args]() {
        try {
          return run_render(*args);
        } catch (const viz::RenderUnavailable& error) {
          std::cerr << "ferry render: " << error.what() << "\n";
          return static_cast<int>(kCheckFailed);
        }
      };
    }};

}  // namespace
}  // namespace ferry::app
