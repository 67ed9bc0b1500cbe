// Renders hand-made scenes and checks chosen pixels against colours computed from the shading model
// stated in viz/renderer.h (headlight Lambert + ambient; faces seen head-on show their exact colour).
#include "viz/renderer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "common/errors.h"
#include "common/output_ownership.h"
#include "support/scratch_folder.h"
#include "viz/camera.h"
#include "viz/draw_scene.h"
#include "viz/image.h"
#include "viz_test_support.h"

namespace ferry::viz {
namespace {
using geometry::Vec3;
using testing::colour_distance;
using testing::describe;
using testing::kColourTolerance;

const Color kBackground{1, 1, 1};
const Color kFloor{0.80, 0.80, 0.78};
const Color kRegion{0.90, 0.20, 0.15, 0.5};
const Color kPath{0.10, 0.30, 0.90};
const Color kBox{0.20, 0.70, 0.30};

Eigen::Affine3d placed(const Vec3& centre, const Vec3& scale) {
  Eigen::Affine3d X = Eigen::Affine3d::Identity();
  X.translate(centre);
  X.scale(scale);
  return X;
}

// A 5 m workspace floor, one translucent region sphere, an opaque box and a straight path above the floor.
DrawScene known_scene() {
  DrawScene scene;
  scene.background = kBackground;
  scene.meshes.push_back({unit_disc(), placed(Vec3::Zero(), Vec3(5, 5, 1)), kFloor});
  scene.meshes.push_back({unit_sphere(), placed(Vec3(2, 1, 0), Vec3(1, 1, 1)), kRegion});
  scene.meshes.push_back({unit_box(), placed(Vec3(-2, 2, 0.25), Vec3(0.6, 0.6, 0.5)), kBox});
  scene.polylines.push_back({{Vec3(-3, -3, 0.5), Vec3(3, -3, 0.5)}, kPath, 6});
  return scene;
}

std::array<std::uint8_t, 3> pixel_at(const Renderer& renderer, const Camera& camera, const Image& image,
                                     const Vec3& p_W) {
  const Eigen::Vector3d p = renderer.project(camera, p_W);
  return image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
}

TEST(Renderer, TopDownPixelsMatchTheShadingModel) {
  FERRY_MAKE_RENDERER_OR_SKIP(renderer, 640, 480, 2);
  const Camera camera = Camera::top_down(geometry::Ball(Vec3::Zero(), 5), 640.0 / 480.0);
  const Image image = renderer->render(known_scene(), camera);
  testing::save_for_inspection(image, "renderer_top_down");
  ASSERT_EQ(image.width, 640);
  ASSERT_EQ(image.height, 480);

  // Far from everything (the corner is 9 m from the centre, the floor ends at 5 m): background.
  EXPECT_LE(colour_distance(image.pixel(3, 3), kBackground), kColourTolerance) << describe(image.pixel(3, 3));
  // The floor, seen head-on, shows its exact colour.
  const auto floor = pixel_at(*renderer, camera, image, Vec3(-1, -1, 0));
  EXPECT_LE(colour_distance(floor, kFloor), kColourTolerance) << describe(floor);
  // The region centre: one front layer of the sphere (normal towards the camera) blended over the floor.
  const Color blended{kRegion.a * kRegion.r + (1 - kRegion.a) * kFloor.r,
                      kRegion.a * kRegion.g + (1 - kRegion.a) * kFloor.g,
                      kRegion.a * kRegion.b + (1 - kRegion.a) * kFloor.b};
  const auto region = pixel_at(*renderer, camera, image, Vec3(2, 1, 1));
  EXPECT_LE(colour_distance(region, blended), kColourTolerance) << describe(region);
  // The path is unlit and opaque: its exact colour on a known point of it.
  const auto path = pixel_at(*renderer, camera, image, Vec3(0.7, -3, 0.5));
  EXPECT_LE(colour_distance(path, kPath), kColourTolerance) << describe(path);
  // The top face of the box faces the camera.
  const auto box = pixel_at(*renderer, camera, image, Vec3(-2, 2, 0.5));
  EXPECT_LE(colour_distance(box, kBox), kColourTolerance) << describe(box);
  // 6 px wide line: 4 px beside its axis (1 m = 480 / 10.8 px) it is floor again.
  const Eigen::Vector3d on_line = renderer->project(camera, Vec3(0.7, -3, 0.5));
  const auto beside = image.pixel(static_cast<int>(on_line.x()), static_cast<int>(on_line.y()) + 5);
  EXPECT_LE(colour_distance(beside, kFloor), kColourTolerance) << describe(beside);
}

TEST(Renderer, TopDownCameraFitsTheWorkspace) {
  FERRY_MAKE_RENDERER_OR_SKIP(renderer, 400, 300, 1);
  const geometry::Ball workspace(Vec3(1, -2, 0), 5);
  const Camera camera = Camera::top_down(workspace, 400.0 / 300.0);
  // x to the right, y up, the centre in the middle, the whole disc inside the picture.
  const Eigen::Vector3d centre = renderer->project(camera, workspace.center);
  EXPECT_NEAR(centre.x(), 200, 1e-9);
  EXPECT_NEAR(centre.y(), 150, 1e-9);
  const Eigen::Vector3d right = renderer->project(camera, workspace.center + Vec3(5, 0, 0));
  const Eigen::Vector3d top = renderer->project(camera, workspace.center + Vec3(0, 5, 0));
  EXPECT_GT(right.x(), centre.x());
  EXPECT_LT(top.y(), centre.y());
  EXPECT_GT(top.y(), 0);
  EXPECT_LT(right.x(), 400);
}

TEST(Renderer, PerspectiveViewSeesTheFittedWorkspace) {
  FERRY_MAKE_RENDERER_OR_SKIP(renderer, 320, 240, 2);
  const geometry::Ball workspace(Vec3::Zero(), 5);
  const Camera camera = Camera::perspective(workspace, 320.0 / 240.0);
  // Every point of the fitted ball projects inside the image and in front of the camera.
  for (const Vec3& d : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)}) {
    const Eigen::Vector3d p = renderer->project(camera, 5 * d);
    EXPECT_GT(p.z(), 0);
    EXPECT_GE(p.x(), 0);
    EXPECT_LE(p.x(), 320);
    EXPECT_GE(p.y(), 0);
    EXPECT_LE(p.y(), 240);
  }
  DrawScene scene = known_scene();
  const Image image = renderer->render(scene, camera);
  testing::save_for_inspection(image, "renderer_perspective");
  // An opaque sphere's pixel at its projected centre is its colour times a Lambert factor in
  // [ambient, 1]: the hue is kept, so green dominates and red/blue stay in the box colour's ratio.
  const auto box = pixel_at(*renderer, camera, image, Vec3(-2, 2, 0.5));
  EXPECT_GT(box[1], box[0]);
  EXPECT_GT(box[1], box[2]);
  EXPECT_GE(box[1], static_cast<int>(kBox.g * Renderer::kAmbient * 255) - kColourTolerance);
  EXPECT_GT(testing::distinct_colours(image), 50);
}

TEST(Renderer, OverlayMarkersLabelsLegendAndTitle) {
  FERRY_MAKE_RENDERER_OR_SKIP(renderer, 640, 480, 2);
  const Camera camera = Camera::top_down(geometry::Ball(Vec3::Zero(), 5), 640.0 / 480.0);
  DrawScene scene = known_scene();
  const Color marker_colour{0.95, 0.6, 0.05};
  scene.markers.push_back({Vec3(-3, 3, 0), marker_colour, MarkerShape::kSquare, 14});
  scene.labels.push_back({Vec3(0, 2, 0), "pi1", Color{0, 0, 0}, 18, Eigen::Vector2d::Zero(), true});
  scene.title = "Known scene";
  scene.legend.push_back({"path", kPath, LegendEntry::Kind::kLine, MarkerShape::kCircle});
  const Image with_overlay = renderer->render(scene, camera);
  testing::save_for_inspection(with_overlay, "renderer_overlay");
  const auto marker = pixel_at(*renderer, camera, with_overlay, Vec3(-3, 3, 0));
  EXPECT_LE(colour_distance(marker, marker_colour), kColourTolerance) << describe(marker);

  // The label, legend and title change pixels only where they are drawn.
  const Image plain = renderer->render(known_scene(), camera);
  int changed_top = 0, changed_bottom = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      if (with_overlay.pixel(x, y) != plain.pixel(x, y)) (y < 60 ? changed_top : changed_bottom)++;
    }
  }
  EXPECT_GT(changed_top, 200);     // title and legend box
  EXPECT_GT(changed_bottom, 100);  // label and marker
}

// A scene at step k of a small animation: a box and a sphere moving (the sphere passes under the
// translucent region), a path growing by a few points per step, and a translucent ghost moving
// across the region. Step 5 restarts the path (a new round) with another colour. A second path
// exists in steps 2…5 only (a body that starts and stops moving), and one mesh exists from step 3 on.
DrawScene animated_scene(int k) {
  DrawScene scene = known_scene();
  scene.meshes.push_back({unit_sphere(), placed(Vec3(0.4 * k, 1, 0.3), Vec3(0.3, 0.3, 0.3)), kBox});
  scene.meshes[2].X_WM = placed(Vec3(-2 + 0.3 * k, 2 - 0.2 * k, 0.25), Vec3(0.6, 0.6, 0.5));
  scene.meshes.push_back({unit_sphere(), placed(Vec3(3 - 0.35 * k, 0.5, 0.6), Vec3(0.5, 0.4, 0.4)),
                          kPath.with_alpha(0.4)});
  Polyline path{{}, k < 5 ? kPath : kBox, 3};
  for (int p = 0; p <= 40 * (k < 5 ? k : k - 5) + 1; ++p) {
    path.points_W.push_back(Vec3(-4 + 0.05 * p, -1 + std::sin(0.2 * p), 0.4));
  }
  scene.polylines.push_back(path);
  if (k >= 2 && k <= 5) scene.polylines.push_back({{Vec3(-4, 3, 0.4), Vec3(-1, 4, 0.4), Vec3(1, 3.5 - 0.2 * k, 0.4)}, kBox, 5});
  if (k >= 3) scene.meshes.push_back({unit_box(), placed(Vec3(3, -2, 0.2), Vec3(0.5, 0.5, 0.4)), kPath});
  return scene;
}

// render() redraws only the pixels that can differ from the previous picture; every picture must
// equal, bit for bit, what a renderer drawing everything afresh gives (both are the same GL
// rasteriser on the same primitives, so no tolerance).
void expect_redraws_equal_fresh_renders(const Camera& camera, int width, int height, int supersample) {
  FERRY_MAKE_RENDERER_OR_SKIP(incremental, width, height, supersample);
  for (int k = 0; k < 8; ++k) {
    const DrawScene scene = animated_scene(k);
    const Image redrawn = incremental->render(scene, camera);
    const Image fresh = Renderer(width, height, supersample).render(scene, camera);
    int differing = 0;
    for (std::size_t b = 0; b < fresh.rgb.size(); ++b) differing += redrawn.rgb[b] != fresh.rgb[b];
    EXPECT_EQ(differing, 0) << "step " << k;
    if (k == 4) testing::save_for_inspection(redrawn, "renderer_redrawn_step4");
  }
  // A step back in time changes almost everything at once.
  EXPECT_EQ(incremental->render(animated_scene(1), camera).rgb, Renderer(width, height, supersample).render(animated_scene(1), camera).rgb);
}

TEST(Renderer, RedrawingChangedPixelsEqualsFreshRenderTopDown) {
  expect_redraws_equal_fresh_renders(Camera::top_down(geometry::Ball(Vec3::Zero(), 5), 480.0 / 320.0), 480, 320, 2);
}

TEST(Renderer, RedrawingChangedPixelsEqualsFreshRenderPerspective) {
  expect_redraws_equal_fresh_renders(Camera::perspective(geometry::Ball(Vec3::Zero(), 5), 400.0 / 300.0), 400, 300, 3);
}

TEST(Renderer, RejectsBadSizes) {
  EXPECT_THROW(Renderer(8, 480), InputError);
  EXPECT_THROW(Renderer(640, 480, 7), InputError);
}

}  // namespace
}  // namespace ferry::viz

namespace ferry::viz {
namespace {

// The mark that lets a later run replace the file (common/output_ownership.h) is metadata only: the
// PNG decodes to the same pixels, the JPEG still decodes, and both are recognised as Ferry's.
TEST(ImageFile, CarriesFerrysMarkWithoutChangingPixels) {
  const test::ScratchFolder scratch("image_mark");
  Image image(16, 8, Color{0.2, 0.4, 0.6, 1.0});
  image.rgb[0] = 255;
  for (const std::string name : {"a.png", "a.jpg"}) {
    const std::filesystem::path path = scratch.path() / name;
    write_image(path, image);
    EXPECT_TRUE(replaceable_by_ferry(path)) << name;
    const Image back = read_image(path);
    ASSERT_EQ(back.width, 16);
    ASSERT_EQ(back.height, 8);
    if (name == "a.png") {
      EXPECT_EQ(back.rgb, image.rgb);
    }
    write_image(path, image);  // its own file: replaced
  }
  std::ofstream(scratch.path() / "photo.png") << "the user's photo";
  EXPECT_THROW(write_image(scratch.path() / "photo.png", image), InputError);
}

}  // namespace
}  // namespace ferry::viz
