#include "apps/run_figures.h"

#include <algorithm>
#include <chrono>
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

using Progress = std::function<void(const std::string&)>;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The figure stage's progress lines: one per figure, "figure 3 of 9: fig2_round1.png in 1.2 s, ETA
// 10 s" (the still figures left at the mean time per still figure so far; the video, last, takes
// longer and has its own ETA from its frames), and the video's frames.
class FigureProgress {
 public:
  FigureProgress(const Progress& say, int total, bool video) : say_(say), total_(total), video_(video), start_(Clock::now()) {}
  void started() { item_start_ = Clock::now(); }
  void finished(const std::string& what) {
    ++done_;
    if (!say_) return;
    const double elapsed = seconds_since(start_);
    const int stills_left = total_ - done_ - (video_ ? 1 : 0);
    std::string eta;
    if (stills_left > 0) eta = ", " + pipeline::eta_text(elapsed / done_ * stills_left) + (video_ ? " and then the video" : "");
    else if (done_ < total_) eta = ", the video next";
    say_("figure " + std::to_string(done_) + " of " + std::to_string(total_) + ": " + what + " in " +
         pipeline::fixed(seconds_since(item_start_), 1) + " s" + eta);
  }
  // About ten lines over a video: "video: frame 270 of 900, ETA 8 s".
  void frame(int done, int frames) {
    if (!say_ || done == frames || done % std::max(1, frames / 10) != 0) return;
    const double elapsed = seconds_since(item_start_);
    say_("video: frame " + pipeline::grouped(static_cast<std::uint64_t>(done)) + " of " + pipeline::grouped(static_cast<std::uint64_t>(frames)) + ", " +
         pipeline::eta_text(elapsed / done * (frames - done)));
  }

 private:
  const Progress& say_;
  int total_, done_ = 0;
  bool video_;  ///< the last item is the video
  Clock::time_point start_, item_start_;
};

// Figures are drawn from this run's own outputs. One that cannot be drawn (a round without samples,
// a graph past viz's limits) becomes a note in the report.
void draw_figure(pipeline::FigureList& figures, FigureProgress& progress, const std::string& what, const std::function<void()>& draw) {
  progress.started();
  try {
    draw();
    progress.finished(what);
  } catch (const InputError& error) {
    figures.notes.push_back(what + " skipped: " + error.what());
    progress.finished(what + " skipped");
  }
}

class VizFigures : public pipeline::FigureDrawer {
 public:
  explicit VizFigures(bool video) : video_(video) {}

  pipeline::FigureList draw(const scenario::Scenario& s, const pipeline::RunResult& run, const std::string& ts_dot, OutputFolder& out,
                            const Progress& say) override {
    pipeline::FigureList figures;
    const scenario::Trajectory& trajectory = run.trajectory;
    std::vector<std::size_t> motion_rounds;
    for (std::size_t k = 0; k < trajectory.rounds.size(); ++k)
      if (moves(trajectory.rounds[k].actions)) motion_rounds.push_back(k);
    // Fig. 3, a Fig. 2 per motion round, Fig. 4, the time series and the video.
    const bool drawn_from_trajectory = !trajectory.samples.empty();
    const int total = run.planned.from_plan + (drawn_from_trajectory ? static_cast<int>(motion_rounds.size()) + !motion_rounds.empty() + 1 + video_ : 0);
    FigureProgress progress(say, total, drawn_from_trajectory && video_);
    if (run.planned.from_plan) draw_transition_system(figures, progress, run.planned, ts_dot, out);
    if (!drawn_from_trajectory) return figures;
    try {
      viz::FigureOptions figure;
      std::vector<int> snapshot_rounds;
      for (const std::size_t k : motion_rounds) {
        const std::string name = "fig2_round" + std::to_string(k) + ".png";
        draw_figure(figures, progress, name, [&] {
          viz::write_image(out.file(name), viz::render_round_paths(s, trajectory, static_cast<int>(k), figure));
          figures.files.push_back({name, "Round " + std::to_string(k) + " (Fig. 2 style): " + scenario::describe_round(s, trajectory.rounds[k].actions)});
          if (snapshot_rounds.size() < 2) snapshot_rounds.push_back(static_cast<int>(k));
        });
      }
      if (!motion_rounds.empty()) {
        draw_figure(figures, progress, "fig4.png", [&] {
          require_input(!snapshot_rounds.empty(), "no Fig. 2 round could be drawn");
          viz::write_image(out.file("fig4.png"), viz::render_round_snapshots(s, trajectory, snapshot_rounds, figure));
          figures.files.push_back({"fig4.png", "Snapshots (start, middle, end) of the first motion rounds (Fig. 4 style)"});
        });
      }
      draw_figure(figures, progress, "timeseries.png", [&] {
        viz::write_image(out.file("timeseries.png"), viz::render_timeseries(s, trajectory, figure));
        figures.files.push_back({"timeseries.png", viz::kTimeseriesCaption});
      });
      if (video_) {
        viz::VideoOptions video;
        // At most 30 s of video (900 frames at 30 fps): long runs play faster than real time. Frames
        // are anti-aliased like the still figures (docs/figures.md).
        const double duration = trajectory.samples.back().t - trajectory.samples.front().t;
        video.speed = std::max(1.0, duration / 30.0);
        draw_figure(figures, progress, "video.mp4", [&] {
          viz::TrajectoryVideo writer(out.file("video.mp4"), s, trajectory, figure, video);
          const viz::VideoReport report = writer.write([&](int done, int frames) { progress.frame(done, frames); });
          figures.files.push_back({"video.mp4", "Animation of the whole run (" + pipeline::grouped(static_cast<std::uint64_t>(report.frames)) + " frames, " + report.codec +
                                                    ", " + pipeline::fixed(video.speed, 1) + "x real time)"});
        });
      }
    } catch (const viz::RenderUnavailable& error) {
      figures.notes.push_back(std::string("figures skipped: rendering is unavailable on this machine (") + error.what() + ")");
    }
    return figures;
  }

 private:
  // Fig. 3: the whole TS from the DOT text of ts.dot (empty when the TS was beyond the DOT limits),
  // checked against the plan.json already written beside it; a TS too large to draw whole gives the
  // plan's neighbourhood instead (its states and some of their direct successors).
  static void draw_transition_system(pipeline::FigureList& figures, FigureProgress& progress, const pipeline::PlannedRounds& planned,
                                     const std::string& ts_dot, OutputFolder& out) {
    const ltl::TsCounts& ts = planned.plan.ts;
    const bool drawable_whole = !ts_dot.empty() && viz::drawable_whole(ts);
    const bool satisfied = planned.plan.status == ltl::PlanStatus::kSatisfied;
    if (!drawable_whole && satisfied) {
      draw_figure(figures, progress, "fig3.png", [&] {
        const viz::NeighbourhoodSummary n = viz::render_plan_neighbourhood(planned.problem, planned.plan, out.file("fig3.png"));
        figures.files.push_back({"fig3.png", "The plan's neighbourhood in the transition system (Fig. 3): its " + pipeline::grouped(static_cast<std::uint64_t>(n.plan_states)) +
                                                 " states and " + pipeline::grouped(static_cast<std::uint64_t>(n.successors_drawn)) + " of their direct successors; the TS has " +
                                                 pipeline::grouped(n.reachable) + " reachable states and " + pipeline::grouped(n.transitions) +
                                                 " transitions, too many to draw whole (" + pipeline::grouped(n.successors_left_out) +
                                                 " rounds from plan states not drawn)"});
      });
      return;
    }
    if (!drawable_whole) {
      progress.started();
      progress.finished("fig3.png skipped");
      if (!ts_dot.empty())
        figures.notes.push_back("Fig. 3 skipped: the transition system has " + pipeline::grouped(ts.reachable) + " reachable states and " +
                                pipeline::grouped(ts.transitions) + " transitions, more than Graphviz draws readably (" +
                                pipeline::grouped(viz::kMaxDrawnStates) + " states, " + pipeline::grouped(viz::kMaxDrawnEdges) + " edges); ts.dot has it all");
      return;
    }
    draw_figure(figures, progress, "fig3.png", [&] {
      // Without a plan (unsatisfiable) the graph is drawn unmarked.
      const bool marked = planned.plan.status == ltl::PlanStatus::kSatisfied;
      const viz::TsGraphSummary graph = viz::render_transition_system_text(ts_dot, out.file("ts.dot").string(),
                                                                           marked ? out.file("plan.json") : std::filesystem::path(),
                                                                           out.file("fig3.png"));
      figures.files.push_back({"fig3.png", "The transition system (Fig. 3): " + pipeline::grouped(graph.states) + " reachable states, " +
                                               pipeline::grouped(graph.transitions) + " transitions; initial state green" +
                                               (marked ? ", plan in blue" : "")});
    });
  }

  bool video_;
};
#else
class NoFigures : public pipeline::FigureDrawer {
 public:
  pipeline::FigureList draw(const scenario::Scenario&, const pipeline::RunResult&, const std::string&, OutputFolder&,
                            const std::function<void(const std::string&)>&) override {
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
