#pragma once
// The paper's figures made from a scenario and a trajectory (Sec. 5): the paths of one round over the
// workspace (Fig. 2), snapshots of chosen rounds (Fig. 4), time series of φ, V and the clearance,
// and an animation of the whole run. Figure 3 (the transition system) is in viz/ts_graph.h.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "scenario/trajectory.h"
#include "viz/camera.h"
#include "viz/image.h"

namespace ferry::viz {

struct FigureOptions {
  int width = 1280, height = 720;  ///< pixels of the whole figure
  int supersample = 2;             ///< anti-aliasing factor (1 = none)
  bool ellipsoids = false;         ///< bodies as their ellipsoid unions instead of their meshes
  bool base_paths = false;         ///< trace the agents' bases instead of their end-effectors
};

/// The samples [begin, end) of round `round`; throws ferry::InputError naming the round when the
/// trajectory has no sample of it.
std::pair<std::size_t, std::size_t> round_samples(const scenario::Trajectory& trajectory, int round);
/// Distinct round indices present in the trajectory, in order.
std::vector<int> rounds_in(const scenario::Trajectory& trajectory);
/// The actions of round `round`: from the sidecar's round record, else from the scenario's explicit
/// rounds; null when unknown.
const scenario::Round* round_actions(const scenario::Scenario& scenario, const scenario::Trajectory& trajectory, int round);
/// Those actions in words (scenario::describe_round: "a1 transport o1 pi1->pi2, a2 goto pi2->pi1");
/// "" when unknown.
std::string describe_round(const scenario::Scenario& scenario, const scenario::Trajectory& trajectory, int round);

/// Fig. 2: top-down view of the workspace and regions with the path of every agent (end-effector or
/// base) and object during `round`, start and end markers, the bodies at the end of the round (and
/// faintly at its start), a legend and a title.
Image render_round_paths(const scenario::Scenario& scenario, const scenario::Trajectory& trajectory, int round,
                         const FigureOptions& options);
/// Fig. 2's camera: top-down, with the workspace fitted into the part of the picture that the title
/// (above) and the legend (at the right) leave free.
Camera round_paths_camera(const scenario::Scenario& scenario, const FigureOptions& options);

/// Fig. 4: one row per round, three perspective panels each (start, middle and end of the round),
/// with the paths travelled so far.
Image render_round_snapshots(const scenario::Scenario& scenario, const scenario::Trajectory& trajectory,
                             const std::vector<int>& rounds, const FigureOptions& options);

/// Fig. 4's layout: the size of its panels and of each row's caption above them (pixels), the region
/// labels' cap height, and the camera all panels share (the whole workspace, every region and
/// everything that moves in `rounds`). Throws ferry::InputError as render_round_snapshots does.
struct SnapshotLayout {
  int panel_width = 0, panel_height = 0, caption = 0;
  double label_height_px = 0;
  Camera camera;
};
SnapshotLayout round_snapshots_layout(const scenario::Scenario& scenario, const scenario::Trajectory& trajectory,
                                     const std::vector<int>& rounds, const FigureOptions& options);

/// φ(t), V(t) and the clearances (viz/clearance.h: the smallest gap between two bodies, and to the
/// workspace boundary, with a red line at 0 for contact and a legend) over the whole trajectory,
/// three stacked plots with axes, ticks and labels; rounds are marked by alternating bands.
/// Drawn in 2-D only (no OpenGL needed).
Image render_timeseries(const scenario::Scenario& scenario, const scenario::Trajectory& trajectory,
                        const FigureOptions& options);
/// The time series' caption for a report: what each plot and line shows.
inline constexpr const char* kTimeseriesCaption =
    "phi(t) and V(t) of each round (undefined, so not drawn, in grasp and release rounds: the plots say so in those rounds' bands), and the clearances: green the "
    "smallest gap between two bodies (an agent and the object it holds count as one body), brown the smallest margin of "
    "any body inside the workspace, the red line at 0 contact (reached when a grasper touches its object); rounds as "
    "alternating bands";

/// The most frames one video may have: 30 min of video at 30 fps.
inline constexpr int kMaxVideoFrames = 54000;

struct VideoOptions {
  double fps = 30;          ///< frames per second of the video
  double speed = 1;         ///< trajectory seconds per video second
  int round = -1;           ///< only this round, or every round when -1
  std::string codec = "avc1";  ///< FourCC; "avc1" (H.264) falls back to "mp4v" when unavailable
  bool top_down = true;     ///< top-down camera (else the perspective preset)
};

struct VideoReport {
  int frames = 0;
  std::string codec;        ///< the FourCC actually used
  double duration = 0;      ///< s of video
  std::string encoder;      ///< FFmpeg's encoder that wrote it ("libx264", "mpeg4", …)
};

/// The frames of an animation of the trajectory: bodies, the paths travelled so far in the current
/// round, and a time and round overlay. Frame f shows the last sample at or before
/// t_first + f · speed / fps.
class TrajectoryAnimation {
 public:
  /// Throws ferry::InputError on an empty trajectory, a missing round or a non-positive speed or fps;
  /// viz::RenderUnavailable when EGL cannot start. Keeps references to `scenario` and `trajectory`.
  TrajectoryAnimation(const scenario::Scenario& scenario, const scenario::Trajectory& trajectory,
                      const FigureOptions& options, const VideoOptions& video);
  ~TrajectoryAnimation();
  TrajectoryAnimation(const TrajectoryAnimation&) = delete;
  TrajectoryAnimation& operator=(const TrajectoryAnimation&) = delete;

  int frames() const;
  Image frame(int index);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A video of a TrajectoryAnimation in two steps, so that a caller finds every bad video option
/// before it writes any file: the constructor checks the options (speed, fps, codec, size), starts the
/// renderer and opens the encoder on a temporary file beside `path` (ferry::InputError when the
/// path's folder is missing or no encoder opens); write() encodes every frame and moves the file into
/// place. Destroyed before write(), it leaves no file. Keeps references to `scenario` and `trajectory`.
class TrajectoryVideo {
 public:
  TrajectoryVideo(const std::filesystem::path& path, const scenario::Scenario& scenario,
                  const scenario::Trajectory& trajectory, const FigureOptions& options, const VideoOptions& video);
  ~TrajectoryVideo();
  TrajectoryVideo(const TrajectoryVideo&) = delete;
  TrajectoryVideo& operator=(const TrajectoryVideo&) = delete;

  /// `on_frame(done, frames)`, when given, is called after each frame is rendered.
  VideoReport write(const std::function<void(int, int)>& on_frame = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// TrajectoryVideo(...).write(): both steps at once.
VideoReport write_trajectory_video(const std::filesystem::path& path, const scenario::Scenario& scenario,
                                   const scenario::Trajectory& trajectory, const FigureOptions& options,
                                   const VideoOptions& video);

}  // namespace ferry::viz
