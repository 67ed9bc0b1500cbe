#include "apps/run_figures.h"

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "common/errors.h"
#include "pipeline/number_text.h"
#include "scenario/plan_actions.h"
#ifdef FERRY_WITH_RENDERING
#include "viz/figures.h"
#include "viz/renderer.h"
#include "viz/ts_graph.h"
#endif

namespace ferry::app {
namespace {

#ifdef FERRY_WITH_RENDERING
bool moves(const scenario::Round& round) {
  return std::any_of(round.begin(), round.end(), [](const scenario::Action& a) {
    return a.type == scenario::ActionType::kGoto || a.type == scenario::ActionType::kTransport;
  });
}

// Figures are drawn from this run's own outputs. One that cannot be drawn (a round without samples,
// a graph past viz's limits) becomes a note in the report.
void draw_figure(pipeline::FigureList& figures, const std::string& what, const std::function<void()>& draw) {
  try {
    draw();
  } catch (const InputError& error) {
    figures.notes.push_back(what + " skipped: " + error.what());
  }
}

class VizFigures : public pipeline::FigureDrawer {
 public:
  explicit VizFigures(bool video) : video_(video) {}

  pipeline::FigureList draw(const scenario::Scenario& s, const pipeline::RunResult& run, const std::string& ts_dot, OutputFolder& out) override {
    pipeline::FigureList figures;
    if (!ts_dot.empty()) draw_transition_system(figures, run.planned, ts_dot, out);
    const scenario::Trajectory& trajectory = run.trajectory;
    if (trajectory.samples.empty()) return figures;
    try {
      viz::FigureOptions figure;
      std::vector<int> snapshot_rounds;
      for (std::size_t k = 0; k < trajectory.rounds.size(); ++k) {
        if (!moves(trajectory.rounds[k].actions)) continue;
        const std::string name = "fig2_round" + std::to_string(k) + ".png";
        draw_figure(figures, "Fig. 2 of round " + std::to_string(k), [&] {
          viz::write_image(out.file(name), viz::render_round_paths(s, trajectory, static_cast<int>(k), figure));
          figures.files.push_back({name, "Round " + std::to_string(k) + " (Fig. 2 style): " + scenario::describe_round(s, trajectory.rounds[k].actions)});
          if (snapshot_rounds.size() < 2) snapshot_rounds.push_back(static_cast<int>(k));
        });
      }
      if (!snapshot_rounds.empty()) {
        draw_figure(figures, "Fig. 4", [&] {
          viz::write_image(out.file("fig4.png"), viz::render_round_snapshots(s, trajectory, snapshot_rounds, figure));
          figures.files.push_back({"fig4.png", "Snapshots (start, middle, end) of the first motion rounds (Fig. 4 style)"});
        });
      }
      draw_figure(figures, "The time series", [&] {
        viz::write_image(out.file("timeseries.png"), viz::render_timeseries(s, trajectory, figure));
        figures.files.push_back({"timeseries.png", "phi(t), V(t) and the minimum clearance per round"});
      });
      if (video_) {
        viz::VideoOptions video;
        // At most 30 s of video (900 frames at 30 fps): long runs play faster than real time. Frames
        // are anti-aliased like the still figures (about 8 ms a frame, docs/figures.md).
        const double duration = trajectory.samples.back().t - trajectory.samples.front().t;
        video.speed = std::max(1.0, duration / 30.0);
        draw_figure(figures, "The video", [&] {
          const viz::VideoReport report = viz::write_trajectory_video(out.file("video.mp4"), s, trajectory, figure, video);
          figures.files.push_back({"video.mp4", "Animation of the whole run (" + std::to_string(report.frames) + " frames, " + report.codec +
                                                    ", " + pipeline::fixed(video.speed, 1) + "x real time)"});
        });
      }
    } catch (const viz::RenderUnavailable& error) {
      figures.notes.push_back(std::string("figures skipped: rendering is unavailable on this machine (") + error.what() + ")");
    }
    return figures;
  }

 private:
  // Fig. 3 from the DOT text of ts.dot, checked against the plan.json already written beside it.
  static void draw_transition_system(pipeline::FigureList& figures, const pipeline::PlannedRounds& planned, const std::string& ts_dot,
                                     OutputFolder& out) {
    const ltl::TsCounts& ts = planned.plan.ts;
    if (ts.reachable > static_cast<std::uint64_t>(viz::kMaxDrawnStates) || ts.transitions > static_cast<std::uint64_t>(viz::kMaxDrawnEdges)) {
      figures.notes.push_back("Fig. 3 skipped: the transition system has " + std::to_string(ts.reachable) + " reachable states and " +
                              std::to_string(ts.transitions) + " transitions, more than Graphviz draws readably (" +
                              std::to_string(viz::kMaxDrawnStates) + " states, " + std::to_string(viz::kMaxDrawnEdges) + " edges); ts.dot has it all");
      return;
    }
    draw_figure(figures, "Fig. 3", [&] {
      // Without a plan (unsatisfiable) the graph is drawn unmarked.
      const bool marked = planned.plan.status == ltl::PlanStatus::kSatisfied;
      const viz::TsGraphSummary graph = viz::render_transition_system_text(ts_dot, out.file("ts.dot").string(),
                                                                           marked ? out.file("plan.json") : std::filesystem::path(),
                                                                           out.file("fig3.png"));
      figures.files.push_back({"fig3.png", "The transition system (Fig. 3): " + std::to_string(graph.states) + " reachable states, " +
                                               std::to_string(graph.transitions) + " transitions; initial state green" +
                                               (marked ? ", plan in blue" : "")});
    });
  }

  bool video_;
};
#else
class NoFigures : public pipeline::FigureDrawer {
 public:
  pipeline::FigureList draw(const scenario::Scenario&, const pipeline::RunResult&, const std::string&, OutputFolder&) override {
    return {{}, {"figures skipped: this build has rendering switched off (FERRY_WITH_RENDERING=OFF)"}};
  }
};
#endif

}  // namespace

std::unique_ptr<pipeline::FigureDrawer> run_figure_drawer(bool video) {
#ifdef FERRY_WITH_RENDERING
  return std::make_unique<VizFigures>(video);
#else
  (void)video;
  return std::make_unique<NoFigures>();
#endif
}

}  // namespace ferry::app
