// Figures 2 and 4, the time series and the video, made from a bundled scenario and a synthetic
// trajectory (tests/viz/synthetic_trajectory.h): sizes, non-blank content and chosen pixels.
#include "viz/figures.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>


#include <filesystem>

#include "common/errors.h"
#include "scenario/scenario.h"
#include "support/scratch_folder.h"
#include "synthetic_trajectory.h"
#include "viz/camera.h"
#include "viz/internal/overlay.h"
#include "viz/renderer.h"
#include "viz/scenario_scene.h"
#include "viz_test_support.h"

namespace ferry::viz {
namespace {
using geometry::Vec3;
using testing::colour_distance;
using testing::describe;
using testing::kColourTolerance;

class Figures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new scenario::Scenario(
        scenario::load_scenario(std::filesystem::path(FERRY_ASSETS_DIR) / "scenarios/paper_sec5_transitions.yaml"));
    trajectory_ = new scenario::Trajectory(testing::synthetic_trajectory(*scenario_));
  }
  static void TearDownTestSuite() {
    delete trajectory_;
    delete scenario_;
  }
  void SetUp() override {
    // Figures create their own renderers; probe once so that a machine without EGL skips.
    FERRY_MAKE_RENDERER_OR_SKIP(probe, 16, 16, 1);
  }
  static scenario::Scenario* scenario_;
  static scenario::Trajectory* trajectory_;
};
scenario::Scenario* Figures::scenario_ = nullptr;
scenario::Trajectory* Figures::trajectory_ = nullptr;

TEST_F(Figures, RoundPathsShowRegionsPathsAndBackground) {
  FigureOptions options;  // 1280 × 720, 2× supersampling
  const Image image = render_round_paths(*scenario_, *trajectory_, 0, options);
  testing::save_for_inspection(image, "fig2");
  ASSERT_EQ(image.width, 1280);
  ASSERT_EQ(image.height, 720);
  EXPECT_GT(testing::distinct_colours(image), 200);

  const Camera camera = round_paths_camera(*scenario_, options);
  auto pixel = [&](const Vec3& p_W) {
    const Eigen::Vector3d p = camera.project(p_W, image.width, image.height);
    return image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
  };
  // Bottom-left corner: 19 m × 11 m from the centre of a 10 m workspace, nothing but background.
  EXPECT_LE(colour_distance(image.pixel(2, 717), Color{1, 1, 1}), kColourTolerance) << describe(image.pixel(2, 717));

  // Region pi3 (a3 leaves it) 0.6 m north of its centre: one front layer of the sphere over the floor.
  // The sphere's normal there has n_z = √(1 − 0.6²) = 0.8, so the headlight gives ambient + (1 − ambient)·0.8.
  const scenario::Region& pi3 = scenario_->regions[2];
  const SceneOptions look;
  const Color floor{0.93, 0.93, 0.91};  // ScenarioScene's floor colour
  const double lambert = Renderer::kAmbient + (1 - Renderer::kAmbient) * 0.8;
  const Color region = region_color(2);
  const double a = look.region_opacity;
  const Color expected{a * region.r * lambert + (1 - a) * floor.r, a * region.g * lambert + (1 - a) * floor.g,
                       a * region.b * lambert + (1 - a) * floor.b};
  const Vec3 p_north = pi3.ball.center + Vec3(0, 0.6, 0);
  const auto region_pixel = pixel(Vec3(p_north.x(), p_north.y(), pi3.ball.center.z() + 0.8));
  EXPECT_LE(colour_distance(region_pixel, expected), kColourTolerance) << describe(region_pixel);

  // a3's end-effector path (unlit, opaque, 3 px wide) at a quarter of the round, far from any region.
  const auto [begin, end] = round_samples(*trajectory_, 0);
  const ScenarioScene scene(*scenario_);
  const std::size_t quarter = begin + (end - begin) / 4;
  const Vec3 on_path = scene.end_effector_position(2, trajectory_->samples[quarter].q[2]);
  const auto path_pixel = pixel(on_path);
  EXPECT_LE(colour_distance(path_pixel, agent_color(2)), kColourTolerance) << describe(path_pixel);
}

// Neither the title nor the legend covers the workspace (issue 16): the workspace's disc lies below
// the title's line and left of the legend box, whose left edge is its grey frame on its top row.
TEST_F(Figures, RoundPathsKeepTitleAndLegendOffTheWorkspace) {
  FigureOptions options;
  const Image image = render_round_paths(*scenario_, *trajectory_, 0, options);
  const Camera camera = round_paths_camera(*scenario_, options);
  const geometry::Ball& w = scenario_->workspace;
  const Eigen::Vector3d top = camera.project(w.center + Vec3(0, w.radius, 0), image.width, image.height);
  const Eigen::Vector3d right = camera.project(w.center + Vec3(w.radius, 0, 0), image.width, image.height);
  DrawScene titled;
  titled.title = "Round 0";
  const internal::OverlayLayout layout = internal::overlay_layout(titled, image.height);
  EXPECT_GT(top.y(), layout.title_bottom);
  int legend_left = -1;
  for (int x = image.width / 2; x < image.width && legend_left < 0; ++x) {
    bool frame = true;
    for (int k = 0; k < 20 && frame; ++k)
      frame = x + k < image.width && colour_distance(image.pixel(x + k, layout.margin), Color{90 / 255.0, 90 / 255.0, 90 / 255.0}) <= 25;
    if (frame) legend_left = x;
  }
  ASSERT_GT(legend_left, 0) << "no legend frame found on row " << layout.margin;
  EXPECT_LT(right.x(), legend_left);
}

// One agent holding its object is a single body: the clearance plot still shows the margin to the
// workspace boundary (brown) instead of being empty (issue 16).
TEST_F(Figures, TimeseriesOfASingleBodyShowsTheWorkspaceMargin) {
  const std::filesystem::path models = std::filesystem::path(FERRY_ASSETS_DIR) / "models";
  const scenario::Scenario alone = scenario::load_scenario_text(
      "name: alone\n"
      "workspace: {center: [0, 0, 0], radius: 10.0}\n"
      "regions:\n"
      "  - {name: pi1, center: [-4, -4.5, 0.2], radius: 1.0}\n"
      "  - {name: pi2, center: [4, 4.5, 0.2], radius: 1.0}\n"
      "checks: {region_workspace_clearance: false}\n"
      "agents:\n"
      "  - {name: a1, model: " + (models / "paper_agent.urdf").string() + ", start: pi1}\n"
      "objects:\n"
      "  - {name: o1, model: " + (models / "cube_0.1.urdf").string() + ", start: pi1}\n"
      "grasped: {a1: o1}\n"
      "rounds:\n"
      "  - {a1: {transport: o1, to: pi2}}\n",
      std::filesystem::path(FERRY_ASSETS_DIR) / "scenarios" / "alone.yaml");
  FigureOptions options;
  options.width = 900;
  options.height = 700;
  const Image image = render_timeseries(alone, testing::synthetic_trajectory(alone), options);
  testing::save_for_inspection(image, "timeseries_one_body");
  const Color boundary{0.55, 0.42, 0.25};  // timeseries.cc's colour of the workspace margin
  int brown = 0;
  for (int y = 2 * image.height / 3; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) brown += colour_distance(image.pixel(x, y), boundary) <= kColourTolerance;
  EXPECT_GT(brown, 300) << "the clearance plot has no workspace-margin curve";
}

// Region labels (issue 16: a region's label set overlapped its neighbour's in Fig. 4): in Fig. 2's
// top-down view and in Fig. 4's panels, for the paper's scenario and for five neighbouring regions
// with long label sets, no two label blocks overlap, none crosses the workspace outline, all are
// inside the picture, and the camera shows the whole workspace.
void expect_labels_apart(const scenario::Scenario& s, const Camera& camera, int width, int height, double label_height_px,
                         bool services, const std::string& view) {
  SCOPED_TRACE(s.name + ", " + view);
  const ScenarioScene world(s);
  DrawScene scene;
  scene.title = "Round 0: a title as long as Fig. 2's, a1 goto dock->shelf_west, a2 goto bench_se->shelf_east";
  SceneOptions look;
  look.label_height_px = label_height_px;
  look.region_services = services;
  world.add_environment(scene, look);
  const internal::Projector project = [&](const Vec3& p) { return camera.project(p, width, height); };
  std::vector<cv::Rect2d> boxes;
  for (const internal::PlacedLabelBlock& placed : internal::place_label_blocks(scene, project, {width, height})) {
    boxes.push_back(placed.box);
    EXPECT_GE(placed.height_px, std::min(8.0, label_height_px));
  }
  ASSERT_EQ(boxes.size(), s.regions.size());
  const cv::Rect2d picture(0, 0, width, height);
  for (std::size_t a = 0; a < boxes.size(); ++a) {
    EXPECT_EQ((boxes[a] & picture).area(), boxes[a].area()) << s.regions[a].name << "'s labels leave the picture";
    for (std::size_t b = a + 1; b < boxes.size(); ++b)
      EXPECT_EQ((boxes[a] & boxes[b]).area(), 0.0) << s.regions[a].name << " and " << s.regions[b].name << " labels overlap";
  }
  // The outline, finely sampled: no point of it inside a label box, and all of it in the picture.
  const geometry::Ball& w = s.workspace;
  for (int k = 0; k < 4096; ++k) {
    const double angle = 2 * M_PI * k / 4096;
    const Eigen::Vector3d p = project(Vec3(w.center.x() + w.radius * std::cos(angle), w.center.y() + w.radius * std::sin(angle), 0.002));
    ASSERT_TRUE(picture.contains({p.x(), p.y()})) << "the workspace outline leaves the picture at angle " << angle;
    for (std::size_t a = 0; a < boxes.size(); ++a)
      ASSERT_FALSE(boxes[a].contains({p.x(), p.y()})) << s.regions[a].name << "'s labels cross the workspace outline";
  }
}

TEST(RegionLabels, NeverOverlapEachOtherOrTheWorkspaceOutline) {
  const std::filesystem::path scenarios = std::filesystem::path(FERRY_ASSETS_DIR) / "scenarios";
  for (const std::filesystem::path& path : {scenarios / "paper_sec5_transitions.yaml", scenarios / "paper_sec5_ltl.yaml",
                                            std::filesystem::path(FERRY_SOURCE_DIR) / "tests/viz/data/five_regions.yaml"}) {
    const scenario::Scenario s = scenario::load_scenario(path);
    const scenario::Trajectory trajectory = testing::synthetic_trajectory(s, 2.0, 0.05);
    FigureOptions options;
    expect_labels_apart(s, round_paths_camera(s, options), options.width, options.height, SceneOptions{}.label_height_px, true, "Fig. 2");
    std::vector<int> rounds = rounds_in(trajectory);
    for (int rows = 1; rows <= std::min<int>(2, static_cast<int>(rounds.size())); ++rows) {
      const SnapshotLayout layout =
          round_snapshots_layout(s, trajectory, std::vector<int>(rounds.begin(), rounds.begin() + rows), options);
      expect_labels_apart(s, layout.camera, layout.panel_width, layout.panel_height, layout.label_height_px, false,
                          "Fig. 4 with " + std::to_string(rows) + " rows");
    }
  }
}

TEST_F(Figures, SnapshotsOfFiveRegionsForInspection) {
  const scenario::Scenario s = scenario::load_scenario(std::filesystem::path(FERRY_SOURCE_DIR) / "tests/viz/data/five_regions.yaml");
  const scenario::Trajectory trajectory = testing::synthetic_trajectory(s, 2.0, 0.05);
  FigureOptions options;
  testing::save_for_inspection(render_round_snapshots(s, trajectory, {0, 1}, options), "fig4_five_regions");
  testing::save_for_inspection(render_round_paths(s, trajectory, 0, options), "fig2_five_regions");
}

// A cooperative group (issue 19: holders and their object highlighted together): while both agents
// hold the bar, a ring in the bar's colour on the floor encloses every ellipsoid of the group, and is
// labelled with it; before the joint grasp there is none. Drawn from a synthetic trajectory whose
// grasp column gives the bar to both holders (docs/formats.md).
TEST_F(Figures, CooperativeGroupsAreOutlinedTogether) {
  const scenario::Scenario s = scenario::load_scenario(std::filesystem::path(FERRY_SOURCE_DIR) / "tests/verify/data/coop_pair.yaml");
  const scenario::Trajectory trajectory = testing::synthetic_trajectory(s, 2.0, 0.05);
  const ScenarioScene world(s);
  const auto group_rings = [&](const scenario::TrajectorySample& sample, DrawScene& scene) {
    world.add_bodies(scene, sample, SceneOptions{});
    std::vector<const Polyline*> rings;
    for (const Polyline& line : scene.polylines)
      if (colour_distance(to_bytes(line.color), object_color(0)) == 0) rings.push_back(&line);
    return rings;
  };
  DrawScene before;
  EXPECT_TRUE(group_rings(trajectory.samples.front(), before).empty()) << "a ring before the joint grasp";
  const auto [begin, end] = round_samples(trajectory, 1);  // the joint transport
  const scenario::TrajectorySample& carrying = trajectory.samples[(begin + end) / 2];
  ASSERT_EQ(carrying.grasp, (std::vector<int>{0, 0}));
  DrawScene scene;
  const std::vector<const Polyline*> rings = group_rings(carrying, scene);
  ASSERT_EQ(rings.size(), 1u);
  const Polyline& ring = *rings[0];
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Vec3& p : ring.points_W) centre += p.head<2>();
  centre /= static_cast<double>(ring.points_W.size());
  const double radius = (ring.points_W[0].head<2>() - centre).norm();
  std::vector<geometry::Ellipsoid> group;
  for (int i = 0; i < 2; ++i) {
    const auto agent = s.agents[i].chain->posed_ellipsoids(s.agents[i].chain->link_poses(carrying.q[i]));
    group.insert(group.end(), agent.begin(), agent.end());
  }
  for (const geometry::Ellipsoid& e : group) EXPECT_LE((e.center().head<2>() - centre).norm() + e.max_semi_axis(), radius * 1.001);
  const bool labelled = std::any_of(scene.labels.begin(), scene.labels.end(), [](const Label& l) { return l.text == "a1+a2 carry bar"; });
  EXPECT_TRUE(labelled);
  FigureOptions options;
  // At the transport's end the group stands in its goal region: that region's name is placed off the
  // ring and off the group's label (it was drawn under both), in a Fig. 4 panel.
  const SnapshotLayout layout = round_snapshots_layout(s, trajectory, {1}, options);
  const internal::Projector project = [&](const Vec3& p) { return layout.camera.project(p, layout.panel_width, layout.panel_height); };
  DrawScene arrived;
  SceneOptions look;
  look.label_height_px = layout.label_height_px;
  world.add_environment(arrived, look);
  world.add_bodies(arrived, trajectory.samples[end - 1], look);
  ASSERT_EQ(arrived.labels.size(), 1u);
  const cv::Rect2d group_label = internal::label_box(arrived.labels[0], project);
  std::vector<Eigen::Vector3d> ring_pixels;
  for (const Polyline& line : arrived.polylines)
    if (colour_distance(to_bytes(line.color), object_color(0)) == 0)
      for (const Vec3& p : line.points_W) ring_pixels.push_back(project(p));
  ASSERT_FALSE(ring_pixels.empty());
  const std::vector<internal::PlacedLabelBlock> placed = internal::place_label_blocks(arrived, project, {layout.panel_width, layout.panel_height});
  ASSERT_EQ(placed.size(), s.regions.size());
  for (std::size_t r = 0; r < placed.size(); ++r) {
    EXPECT_EQ((placed[r].box & group_label).area(), 0.0) << s.regions[r].name << "'s name is under the group's label";
    for (const Eigen::Vector3d& p : ring_pixels)
      EXPECT_FALSE(placed[r].box.contains({p.x(), p.y()})) << s.regions[r].name << "'s name is under the group's ring";
  }
  const Image image = render_round_paths(s, trajectory, 1, options);
  testing::save_for_inspection(image, "fig2_coop_group");
  testing::save_for_inspection(render_round_snapshots(s, trajectory, {1}, options), "fig4_coop_group");
}

// Grasp-only rounds: φ and V are undefined, and the empty stretch of their plots says why itself
// (issue 16), in the note's grey, which no other part of the plot uses.
TEST_F(Figures, TimeseriesSaysGraspOnlyRoundsHaveNoMotion) {
  const scenario::Scenario s = scenario::load_scenario(std::filesystem::path(FERRY_SOURCE_DIR) / "tests/viz/data/five_regions.yaml");
  scenario::Trajectory grasping = testing::synthetic_trajectory(s, 2.0, 0.05);
  int grasp_round = -1;
  for (const scenario::RoundRecord& record : grasping.rounds)
    if (!has_motion(record.actions)) grasp_round = record.index;
  ASSERT_GE(grasp_round, 0) << "the scenario's rounds have a grasp round";
  FigureOptions options;
  const Image without_note = render_timeseries(s, grasping, options);
  for (scenario::TrajectorySample& sample : grasping.samples)
    if (sample.round == grasp_round) sample.phi = sample.V = std::numeric_limits<double>::quiet_NaN();
  const Image with_note = render_timeseries(s, grasping, options);
  testing::save_for_inspection(with_note, "timeseries_grasp_round");
  // The note is mid grey, anti-aliased over the band: pixels of nearly equal channels between dark
  // text and the light band, which the blue and purple curves it replaces are not.
  const auto grey = [&](const Image& image) {
    int count = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const auto p = image.pixel(x, y);
        count += std::abs(p[0] - p[1]) <= 10 && std::abs(p[1] - p[2]) <= 10 && p[0] >= 80 && p[0] <= 210;
      }
    return count;
  };
  EXPECT_GT(grey(with_note), grey(without_note) + 50);
}

TEST_F(Figures, EllipsoidSwitchChangesTheBodiesOnly) {
  FigureOptions options;
  options.width = 640;
  options.height = 360;
  const Image meshes = render_round_paths(*scenario_, *trajectory_, 0, options);
  options.ellipsoids = true;
  const Image ellipsoids = render_round_paths(*scenario_, *trajectory_, 0, options);
  testing::save_for_inspection(ellipsoids, "fig2_ellipsoids");
  int changed = 0;
  for (std::size_t i = 0; i < meshes.rgb.size(); ++i) changed += meshes.rgb[i] != ellipsoids.rgb[i];
  // The bodies differ (spheres are larger than the boxes they enclose) but are a small part of the picture.
  EXPECT_GT(changed, 100);
  EXPECT_LT(changed, static_cast<int>(meshes.rgb.size() / 10));
}

TEST_F(Figures, SnapshotsHavePanelsOfTheRound) {
  FigureOptions options;
  options.width = 1200;
  options.height = 500;
  const Image image = render_round_snapshots(*scenario_, *trajectory_, {0}, options);
  testing::save_for_inspection(image, "fig4");
  ASSERT_EQ(image.width, 1200);
  ASSERT_EQ(image.height, 500);
  EXPECT_GT(testing::distinct_colours(image), 200);
  EXPECT_THROW(render_round_snapshots(*scenario_, *trajectory_, {7}, options), InputError);
}

TEST_F(Figures, TimeseriesIsAPlotOfTheRightSize) {
  FigureOptions options;
  options.width = 900;
  options.height = 700;
  const Image image = render_timeseries(*scenario_, *trajectory_, options);
  testing::save_for_inspection(image, "timeseries");
  ASSERT_EQ(image.width, 900);
  ASSERT_EQ(image.height, 700);
  EXPECT_GT(testing::distinct_colours(image), 20);
}

TEST_F(Figures, VideoHasTheFramesAndSizeAsked) {
  const ferry::test::ScratchFolder scratch;
  const std::filesystem::path path = scratch / "video.mp4";
  FigureOptions options;
  options.width = 320;
  options.height = 240;
  VideoOptions video;
  video.fps = 10;
  video.speed = 2.5;  // the 10 s round in 4 s: 41 frames at 10 fps (both ends included)
  video.codec = "mp4v";
  const VideoReport report = write_trajectory_video(path, *scenario_, *trajectory_, options, video);
  EXPECT_EQ(report.frames, 41);
  EXPECT_EQ(report.codec, "mp4v");
  cv::VideoCapture capture(path.string());
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH)), 320);
  EXPECT_EQ(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT)), 240);
  int frames = 0;
  cv::Mat frame;
  while (capture.read(frame)) ++frames;
  EXPECT_EQ(frames, 41);
}

// Frames of one animation are redrawn only where something changed (viz/renderer.h); each must equal
// the same frame drawn from scratch by a new animation, bit for bit.
TEST_F(Figures, AnimationFramesEqualFramesDrawnFromScratch) {
  FigureOptions options;
  options.width = 480;
  options.height = 270;
  VideoOptions video;
  video.speed = 10;  // 31 frames of the 10 s round
  TrajectoryAnimation animation(*scenario_, *trajectory_, options, video);
  for (int f = 0; f < animation.frames(); ++f) {
    const Image redrawn = animation.frame(f);
    if (f % 6 != 0) continue;  // frames 0, 6, …, 30: the paths appear, grow and the bodies move between them
    TrajectoryAnimation fresh(*scenario_, *trajectory_, options, video);
    EXPECT_EQ(redrawn.rgb, fresh.frame(f).rgb) << "frame " << f;
  }
}

// The default video (H.264 at 1280×720 from the 2×-supersampled frames) shows what the animation
// drew: every decoded frame is compared with the animation's own frame.
TEST_F(Figures, DefaultVideoReproducesTheRenderedFrames) {
  const ferry::test::ScratchFolder scratch;
  const std::filesystem::path path = scratch / "default.mp4";
  const FigureOptions options;  // the defaults of `ferry render --video`
  VideoOptions video;           // avc1, falling back to mp4v
  video.speed = 10;             // the 10 s round in 1 s: 31 frames at 30 fps
  const VideoReport report = write_trajectory_video(path, *scenario_, *trajectory_, options, video);
  ASSERT_EQ(report.frames, 31);
  cv::VideoCapture capture(path.string());
  ASSERT_TRUE(capture.isOpened());
  TrajectoryAnimation animation(*scenario_, *trajectory_, options, video);
  double worst_psnr = 1e9;
  int frames = 0;
  for (cv::Mat decoded; capture.read(decoded); ++frames) {
    ASSERT_LT(frames, animation.frames());
    const Image drawn = animation.frame(frames);
    const cv::Mat drawn_rgb(drawn.height, drawn.width, CV_8UC3, const_cast<std::uint8_t*>(drawn.rgb.data()));
    cv::Mat decoded_rgb;
    cv::cvtColor(decoded, decoded_rgb, cv::COLOR_BGR2RGB);
    worst_psnr = std::min(worst_psnr, cv::PSNR(drawn_rgb, decoded_rgb));
  }
  EXPECT_EQ(frames, 31);
  // Measured on these frames: 4:2:0 chroma alone (libx264 lossless, CRF 0) limited the worst frame to
  // 39.3 dB with swscale's chroma; libx264 veryfast CRF 20 gave 38.1 dB (cv::VideoWriter's old medium
  // CRF 23: 38.1 dB), MPEG-4 at quantiser 3 38.8 dB. With chroma as the mean of 2 x 2 pixels
  // (video.cc), veryfast CRF 20 gives 38.7 dB, superfast 39.4 dB and ultrafast (the default) 39.7 dB. Red and blue swapped gives at most 35.0 dB, chroma taken from one
  // pixel of four (swscale's fast BGR24 path) 35.2 dB, the picture shifted by one pixel at most
  // 26.6 dB: 36.5 dB separates the two groups.
  EXPECT_GT(worst_psnr, 36.5) << "codec " << report.codec << " (" << report.encoder << ")";
}

}  // namespace
}  // namespace ferry::viz
