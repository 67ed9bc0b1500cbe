// Figures 2 and 4 and the animation: a ScenarioScene posed by trajectory samples, drawn by the Renderer.
#include "viz/figures.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>

#include "common/count_text.h"
#include "common/errors.h"
#include "scenario/plan_actions.h"
#include "viz/camera.h"
#include "viz/internal/cv_image.h"
#include "viz/internal/overlay.h"
#include "viz/renderer.h"
#include "viz/scenario_scene.h"
#include "viz/video.h"

namespace ferry::viz {
using geometry::Vec3;
using scenario::Trajectory;
using scenario::TrajectorySample;

namespace {

using internal::kText;
const Color kMarkerGrey{0.55, 0.55, 0.55};

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), pattern, value);
  return buffer;
}

/// What a path follows: the end-effector (or base) of every agent, then every object.
struct PathPoints {
  std::vector<std::vector<Vec3>> agents, objects;
};

PathPoints trace(const ScenarioScene& scene, const Trajectory& trajectory, std::size_t begin, std::size_t end,
                 bool base_paths) {
  const scenario::Scenario& s = scene.scenario();
  PathPoints paths;
  paths.agents.resize(s.agents.size());
  paths.objects.resize(s.objects.size());
  for (std::size_t k = begin; k < end; ++k) {
    const TrajectorySample& sample = trajectory.samples[k];
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      const int a = static_cast<int>(i);
      paths.agents[i].push_back(base_paths ? scene.base_position(a, sample.q[i]) : scene.end_effector_position(a, sample.q[i]));
    }
    for (std::size_t j = 0; j < s.objects.size(); ++j) paths.objects[j].push_back(sample.object_pose[j].translation());
  }
  return paths;
}

// True when the points span more than `tolerance` m: a body that stayed put gets no path line.
bool moves(const std::vector<Vec3>& points, double tolerance = 1e-3) {
  for (const Vec3& p : points) {
    if ((p - points.front()).norm() > tolerance) return true;
  }
  return false;
}

// Consecutive samples are millimetres apart, far below a pixel: keep a point only when it is at least
// `spacing` m from the last one kept (and always the last), which draws the same line with far fewer
// segments.
std::vector<Vec3> thinned(const std::vector<Vec3>& points, double spacing) {
  std::vector<Vec3> kept;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (kept.empty() || k + 1 == points.size() || (points[k] - kept.back()).norm() >= spacing) kept.push_back(points[k]);
  }
  return kept;
}

/// Paths as polylines (objects wide underneath, agents on top) with start and end markers.
/// `spacing` (m) is the thinning distance, a fraction of a pixel at the figure's scale.
void add_paths(DrawScene& scene, const PathPoints& paths, bool markers, double spacing) {
  for (std::size_t j = 0; j < paths.objects.size(); ++j) {
    if (paths.objects[j].empty() || !moves(paths.objects[j])) continue;
    scene.polylines.push_back({thinned(paths.objects[j], spacing), object_color(static_cast<int>(j)), 8});
  }
  for (std::size_t i = 0; i < paths.agents.size(); ++i) {
    if (paths.agents[i].empty() || !moves(paths.agents[i])) continue;
    scene.polylines.push_back({thinned(paths.agents[i], spacing), agent_color(static_cast<int>(i)), 3});
  }
  if (!markers) return;
  auto mark = [&](const std::vector<Vec3>& points, const Color& color) {
    if (points.empty() || !moves(points)) return;
    scene.markers.push_back({points.front(), color, MarkerShape::kCircle, 9});
    scene.markers.push_back({points.back(), color, MarkerShape::kSquare, 9});
  };
  for (std::size_t j = 0; j < paths.objects.size(); ++j) mark(paths.objects[j], object_color(static_cast<int>(j)));
  for (std::size_t i = 0; i < paths.agents.size(); ++i) mark(paths.agents[i], agent_color(static_cast<int>(i)));
}

// A quarter of a pixel of a view that shows the whole workspace across the figure's height.
double path_spacing(const scenario::Scenario& s, const FigureOptions& options) {
  return 0.25 * 2 * s.workspace.radius / options.height;
}

std::vector<LegendEntry> path_legend(const scenario::Scenario& s, bool base_paths) {
  std::vector<LegendEntry> legend;
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    legend.push_back({s.agents[i].name + (base_paths ? " base" : " end-effector"), agent_color(static_cast<int>(i)),
                      LegendEntry::Kind::kLine, MarkerShape::kCircle});
  }
  for (std::size_t j = 0; j < s.objects.size(); ++j) {
    legend.push_back({s.objects[j].name, object_color(static_cast<int>(j)), LegendEntry::Kind::kLine, MarkerShape::kCircle});
  }
  legend.push_back({"start", kMarkerGrey, LegendEntry::Kind::kMarker, MarkerShape::kCircle});
  legend.push_back({"end", kMarkerGrey, LegendEntry::Kind::kMarker, MarkerShape::kSquare});
  return legend;
}

/// What Fig. 4 frames: the whole floor disc of the workspace, every region (its ball's rim and top)
/// and everything that moves in the rounds. The region labels are placed where the picture has room
/// (internal::place_label_blocks), inside it.
std::vector<Vec3> snapshot_points(const scenario::Scenario& s, const PathPoints& paths) {
  std::vector<Vec3> points;
  const Vec3 floor_centre(s.workspace.center.x(), s.workspace.center.y(), 0);
  for (int k = 0; k < 32; ++k) {
    const double angle = 2 * M_PI * k / 32;
    points.push_back(floor_centre + s.workspace.radius * Vec3(std::cos(angle), std::sin(angle), 0));
  }
  for (const scenario::Region& region : s.regions) {
    const geometry::Ball& ball = region.ball;
    for (int k = 0; k < 16; ++k) {
      const double angle = 2 * M_PI * k / 16;
      points.push_back(ball.center + ball.radius * Vec3(std::cos(angle), std::sin(angle), 0));
    }
    points.push_back(ball.center + Vec3(0, 0, ball.radius));
  }
  for (const auto& path : paths.agents) points.insert(points.end(), path.begin(), path.end());
  for (const auto& path : paths.objects) points.insert(points.end(), path.begin(), path.end());
  return points;
}

// Top-down over the workspace, fitted into the part of the picture that the scene's title (above)
// and legend (at the right) leave free, so that neither covers the workspace's rim. A picture too
// small for that gets the whole of it.
Camera clear_top_down(const scenario::Scenario& s, const DrawScene& scene, int width, int height) {
  const internal::OverlayLayout layout = internal::overlay_layout(scene, height);
  double right = layout.legend.width > 0 ? width - layout.legend.width - 2.0 * layout.margin : width;
  double top = layout.title_bottom;
  if (right < width / 2.0) right = width;
  if (top > height / 4.0) top = 0;
  return Camera::top_down_within(s.workspace, width, height, {0, top, right, height - top});
}

std::string round_title(const scenario::Scenario& s, const Trajectory& trajectory, int round) {
  const std::string what = describe_round(s, trajectory, round);
  return "Round " + std::to_string(round) + (what.empty() ? "" : ": " + what);
}

// The last of samples[first, end) at or before t (samples[first] if none is): a moment shown by time,
// not by index, since samples are not evenly spaced where the executor records every step
// (docs/formats.md).
std::size_t last_sample_at_or_before(const std::vector<TrajectorySample>& samples, std::size_t first, std::size_t end,
                                     double t) {
  const auto after = std::upper_bound(samples.begin() + first + 1, samples.begin() + end, t,
                                      [](double time, const TrajectorySample& sample) { return time < sample.t; });
  return static_cast<std::size_t>(after - samples.begin()) - 1;
}

}  // namespace

std::pair<std::size_t, std::size_t> round_samples(const Trajectory& trajectory, int round) {
  const auto& samples = trajectory.samples;
  const auto begin = std::find_if(samples.begin(), samples.end(), [&](const TrajectorySample& s) { return s.round == round; });
  if (begin == samples.end()) {
    std::string present;
    for (int r : rounds_in(trajectory)) present += (present.empty() ? "" : ", ") + std::to_string(r);
    throw InputError("the trajectory has no sample of round " + std::to_string(round) + " (rounds present: " +
                     (present.empty() ? "none" : present) + ")");
  }
  const auto end = std::find_if(begin, samples.end(), [&](const TrajectorySample& s) { return s.round != round; });
  return {static_cast<std::size_t>(begin - samples.begin()), static_cast<std::size_t>(end - samples.begin())};
}

std::vector<int> rounds_in(const Trajectory& trajectory) {
  std::vector<int> rounds;
  for (const TrajectorySample& sample : trajectory.samples) {
    if (rounds.empty() || rounds.back() != sample.round) rounds.push_back(sample.round);
  }
  return rounds;
}

const scenario::Round* round_actions(const scenario::Scenario& s, const Trajectory& trajectory, int round) {
  for (const scenario::RoundRecord& record : trajectory.rounds) {
    if (record.index == round) return &record.actions;
  }
  return round >= 0 && round < static_cast<int>(s.rounds.size()) ? &s.rounds[round] : nullptr;
}

std::string describe_round(const scenario::Scenario& s, const Trajectory& trajectory, int round) {
  const scenario::Round* actions = round_actions(s, trajectory, round);
  return actions ? scenario::describe_round(s, *actions) : "";
}

Image render_round_paths(const scenario::Scenario& s, const Trajectory& trajectory, int round,
                         const FigureOptions& options) {
  const auto [begin, end] = round_samples(trajectory, round);
  const ScenarioScene world(s);
  DrawScene scene;
  SceneOptions look;
  look.ellipsoids = options.ellipsoids;
  world.add_environment(scene, look);
  look.body_opacity = 0.35;  // where the round started, faintly
  world.add_bodies(scene, trajectory.samples[begin], look);
  look.body_opacity = 1.0;
  world.add_bodies(scene, trajectory.samples[end - 1], look);
  add_paths(scene, trace(world, trajectory, begin, end, options.base_paths), true, path_spacing(s, options));
  scene.title = round_title(s, trajectory, round) + "   (t = " + format("%.2f", trajectory.samples[begin].t) +
                " to " + format("%.2f s)", trajectory.samples[end - 1].t);
  scene.legend = path_legend(s, options.base_paths);
  Renderer renderer(options.width, options.height, options.supersample);
  return renderer.render(scene, clear_top_down(s, scene, options.width, options.height));
}

Camera round_paths_camera(const scenario::Scenario& s, const FigureOptions& options) {
  DrawScene layout;
  layout.title = "Round";  // only whether there is one matters
  layout.legend = path_legend(s, options.base_paths);
  return clear_top_down(s, layout, options.width, options.height);
}

SnapshotLayout round_snapshots_layout(const scenario::Scenario& s, const Trajectory& trajectory, const std::vector<int>& rounds,
                                     const FigureOptions& options) {
  require_input(!rounds.empty(), "fig4 needs at least one round");
  SnapshotLayout layout;
  const int rows = static_cast<int>(rounds.size());
  layout.caption = std::max(24, options.height / (rows * 14));
  layout.panel_width = options.width / 3;
  layout.panel_height = options.height / rows - layout.caption;
  require_input(layout.panel_width >= 64 && layout.panel_height >= 64,
                "fig4: " + grouped(static_cast<std::uint64_t>(rows)) + " rounds do not fit in " + std::to_string(options.width) + "x" +
                    std::to_string(options.height) + " pixels (use a larger --size)");
  // Scaled with the panel's smaller side: a tall narrow panel (one row) has no room for larger text.
  layout.label_height_px = std::max(9.0, std::min(layout.panel_width, layout.panel_height) / 30.0);
  const ScenarioScene world(s);
  std::vector<Vec3> framed;
  for (int round : rounds) {
    const auto [begin, end] = round_samples(trajectory, round);
    const std::vector<Vec3> points = snapshot_points(s, trace(world, trajectory, begin, end, true));
    framed.insert(framed.end(), points.begin(), points.end());
  }
  layout.camera = Camera::fit_points(framed, double(layout.panel_width) / layout.panel_height);
  return layout;
}

Image render_round_snapshots(const scenario::Scenario& s, const Trajectory& trajectory, const std::vector<int>& rounds,
                             const FigureOptions& options) {
  const SnapshotLayout layout = round_snapshots_layout(s, trajectory, rounds, options);
  const int rows = static_cast<int>(rounds.size()), columns = 3;
  const int caption = layout.caption, panel_width = layout.panel_width, panel_height = layout.panel_height;
  const Camera& camera = layout.camera;
  const ScenarioScene world(s);
  Renderer renderer(panel_width, panel_height, options.supersample);
  cv::Mat canvas(options.height, options.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const char* moments[] = {"start", "middle", "end"};
  for (int r = 0; r < rows; ++r) {
    const auto [begin, end] = round_samples(trajectory, rounds[r]);
    const int y0 = r * (panel_height + caption);
    const std::string row_title = "(" + std::string(1, char('a' + r)) + ") " + round_title(s, trajectory, rounds[r]);
    internal::draw_text(canvas, row_title, {8.0, y0 + caption * 0.72}, caption * 0.5, kText, false, true);
    for (int c = 0; c < columns; ++c) {
      // The middle by time (the 1 ns allowance keeps an exact middle sample against the rounding of
      // the mean of two times).
      const double t_middle = 0.5 * (trajectory.samples[begin].t + trajectory.samples[end - 1].t) + 1e-9;
      const std::size_t k = c == 0 ? begin : c == 2 ? end - 1 : last_sample_at_or_before(trajectory.samples, begin, end, t_middle);
      DrawScene scene;
      SceneOptions look;
      look.ellipsoids = options.ellipsoids;
      look.label_height_px = layout.label_height_px;
      look.region_services = false;  // too many for its small panels: Fig. 2 and the scenario list them
      world.add_environment(scene, look);
      world.add_bodies(scene, trajectory.samples[k], look);
      add_paths(scene, trace(world, trajectory, begin, k + 1, options.base_paths), false, path_spacing(s, options));
      scene.title = std::string(moments[c]) + ", t = " + format("%.2f s", trajectory.samples[k].t);
      const Image panel = renderer.render(scene, camera);
      internal::to_bgr(panel).copyTo(canvas(cv::Rect(c * panel_width, y0 + caption, panel_width, panel_height)));
      cv::rectangle(canvas, cv::Rect(c * panel_width, y0 + caption, panel_width, panel_height),
                    cv::Scalar(160, 160, 160), 1);
    }
  }
  return internal::from_bgr(canvas);
}

struct TrajectoryAnimation::Impl {
  const scenario::Scenario& s;
  const Trajectory& trajectory;
  VideoOptions video;
  FigureOptions options;
  std::size_t begin = 0, end = 0;
  ScenarioScene world;
  Renderer renderer;
  Camera camera;
  DrawScene environment;
  PathPoints paths;                     // traced once for [begin, end); frames show slices of them
  std::vector<std::size_t> round_begin;  // per sample in [begin, end): first sample of its round
  int frames = 0;

  Impl(const scenario::Scenario& scenario, const Trajectory& t, const FigureOptions& o, const VideoOptions& v)
      : s(scenario), trajectory(t), video(v), options(o), world(scenario), renderer(o.width, o.height, o.supersample) {
    DrawScene titled;
    titled.title = "t";  // every frame has one
    camera = v.top_down ? clear_top_down(s, titled, o.width, o.height) : Camera::perspective(s.workspace, double(o.width) / o.height);
    SceneOptions look;
    look.ellipsoids = o.ellipsoids;
    world.add_environment(environment, look);
  }

  // The paths restart with every round, as in Fig. 2.
  PathPoints slice(std::size_t first, std::size_t last) const {
    PathPoints part;
    auto cut = [&](const std::vector<Vec3>& points) {
      return std::vector<Vec3>(points.begin() + (first - begin), points.begin() + (last - begin));
    };
    for (const auto& points : paths.agents) part.agents.push_back(cut(points));
    for (const auto& points : paths.objects) part.objects.push_back(cut(points));
    return part;
  }
};

TrajectoryAnimation::TrajectoryAnimation(const scenario::Scenario& s, const Trajectory& trajectory,
                                         const FigureOptions& options, const VideoOptions& video) {
  require_input(!trajectory.samples.empty(), "animation: the trajectory has no samples");
  require_input(video.speed > 0 && std::isfinite(video.speed),
                "animation: playback speed must be > 0 (got " + full_precision(video.speed) + ")");
  require_input(video.fps > 0 && video.fps <= 240, "animation: fps must be in (0, 240] (got " + full_precision(video.fps) + ")");
  std::size_t begin = 0, end = trajectory.samples.size();
  if (video.round >= 0) std::tie(begin, end) = round_samples(trajectory, video.round);
  // Bounded before anything is rendered: a tiny speed would ask for billions of frames (and overflow int).
  const double duration = trajectory.samples[end - 1].t - trajectory.samples[begin].t;
  const double frames = 1 + std::floor(duration / video.speed * video.fps + 1e-9);
  require_input(frames <= kMaxVideoFrames,
                "animation: " + full_precision(duration) + " s of trajectory at speed " + full_precision(video.speed) +
                    " and " + full_precision(video.fps) + " fps would take " + (frames < 1e15 ? grouped(static_cast<std::uint64_t>(frames)) : full_precision(frames)) +
                    " frames, at most " + grouped(kMaxVideoFrames) + " are made (raise --speed or lower --fps)");
  impl_ = std::make_unique<Impl>(s, trajectory, options, video);
  Impl& a = *impl_;
  a.begin = begin;
  a.end = end;
  a.paths = trace(a.world, trajectory, a.begin, a.end, options.base_paths);
  for (std::size_t k = a.begin; k < a.end; ++k) {
    const bool new_round = k == a.begin || trajectory.samples[k].round != trajectory.samples[k - 1].round;
    a.round_begin.push_back(new_round ? k : a.round_begin.back());
  }
  a.frames = static_cast<int>(frames);
}

TrajectoryAnimation::~TrajectoryAnimation() = default;

int TrajectoryAnimation::frames() const { return impl_->frames; }

Image TrajectoryAnimation::frame(int index) {
  Impl& a = *impl_;
  FERRY_CHECK(index >= 0 && index < a.frames);
  const auto& samples = a.trajectory.samples;
  const double t = samples[a.begin].t + index * a.video.speed / a.video.fps;
  const std::size_t k = last_sample_at_or_before(samples, a.begin, a.end, t);
  const TrajectorySample& sample = samples[k];
  SceneOptions look;
  look.ellipsoids = a.options.ellipsoids;
  DrawScene scene = a.environment;
  a.world.add_bodies(scene, sample, look);
  add_paths(scene, a.slice(a.round_begin[k - a.begin], k + 1), false, path_spacing(a.s, a.options));
  scene.title = "t = " + format("%6.2f s", sample.t) + "   " + round_title(a.s, a.trajectory, sample.round);
  return a.renderer.render(scene, a.camera);
}

struct TrajectoryVideo::Impl {
  TrajectoryAnimation animation;
  VideoFile file;
  double fps;

  Impl(const std::filesystem::path& path, const scenario::Scenario& s, const Trajectory& trajectory,
       const FigureOptions& options, const VideoOptions& video)
      : animation(s, trajectory, options, video),
        file(path, options.width, options.height, video.fps, video.codec),
        fps(video.fps) {}
};

TrajectoryVideo::TrajectoryVideo(const std::filesystem::path& path, const scenario::Scenario& s,
                                 const Trajectory& trajectory, const FigureOptions& options, const VideoOptions& video)
    : impl_(std::make_unique<Impl>(path, s, trajectory, options, video)) {}

TrajectoryVideo::~TrajectoryVideo() = default;

VideoReport TrajectoryVideo::write(const std::function<void(int, int)>& on_frame) {
  TrajectoryAnimation& animation = impl_->animation;
  VideoFile& file = impl_->file;
  // Frame f is converted and handed to the encoder on a second thread while frame f + 1 renders:
  // the two take similar time, and the renderer's own threads leave a core partly idle.
  Image encoding;
  std::future<void> encoded;
  for (int f = 0; f < animation.frames(); ++f) {
    Image rendered = animation.frame(f);
    if (encoded.valid()) encoded.get();  // rethrows the encoder's error, if any
    encoding = std::move(rendered);
    encoded = std::async(std::launch::async, [&file, &encoding] { file.add(encoding); });
    if (on_frame) on_frame(f + 1, animation.frames());
  }
  if (encoded.valid()) encoded.get();
  file.finish();
  return {file.frames(), file.codec(), file.frames() / impl_->fps, file.encoder()};
}

VideoReport write_trajectory_video(const std::filesystem::path& path, const scenario::Scenario& s,
                                   const Trajectory& trajectory, const FigureOptions& options, const VideoOptions& video) {
  return TrajectoryVideo(path, s, trajectory, options, video).write();
}

}  // namespace ferry::viz
