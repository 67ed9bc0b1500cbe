#pragma once
// What the renderer draws: triangle meshes with a pose and a colour, polylines, point markers, text
// labels anchored in the world, a title and a legend. Everything is in world coordinates (m); the
// renderer knows nothing about scenarios (viz/scenario_scene.h turns a scenario into a DrawScene).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "geometry/ellipsoid.h"
#include "viz/image.h"

namespace ferry::viz {

/// An indexed triangle mesh with per-vertex normals, in its own frame (m).
struct TriangleMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::uint32_t> indices;  ///< three per triangle, counter-clockwise seen from outside
};
using MeshPtr = std::shared_ptr<const TriangleMesh>;

/// The unit sphere (radius 1) centred at the origin.
MeshPtr unit_sphere();
/// The axis-aligned cube of side 1 centred at the origin (flat-shaded faces).
MeshPtr unit_box();
/// The cylinder of radius 1 and length 1 along z, centred at the origin (URDF's convention).
MeshPtr unit_cylinder();
/// The disc of radius 1 in the plane z = 0, facing +z.
MeshPtr unit_disc();
/// A mesh file (OBJ, STL, DAE, … whatever assimp reads), all its parts merged, triangulated, with
/// smooth normals where the file has none. Throws ferry::InputError naming the file on failure.
MeshPtr load_mesh(const std::filesystem::path& path);

/// A mesh placed in the world: vertices map by X_WM, which may scale (ellipsoids are scaled spheres).
/// A colour with a < 1 is drawn translucent, after every opaque mesh, back faces culled.
struct MeshInstance {
  MeshPtr mesh;
  Eigen::Affine3d X_WM = Eigen::Affine3d::Identity();
  Color color;
};

/// A connected line through the points, drawn `width_px` pixels wide (of the output image).
struct Polyline {
  std::vector<geometry::Vec3> points_W;
  Color color;
  double width_px = 3;
  bool keeps_labels_off = false;  ///< label blocks are never placed across it (the workspace outline, a group's ring)
};

enum class MarkerShape { kCircle, kSquare, kTriangle, kDiamond };

/// A flat symbol drawn over the picture at a projected world point (start and end of a path).
struct Marker {
  geometry::Vec3 p_W = geometry::Vec3::Zero();
  Color color;
  MarkerShape shape = MarkerShape::kCircle;
  double size_px = 12;  ///< diameter of the symbol
};

/// Text drawn over the picture next to a projected world point.
struct Label {
  geometry::Vec3 p_W = geometry::Vec3::Zero();
  std::string text;  ///< printable ASCII
  Color color;
  double height_px = 18;          ///< cap height of the font
  Eigen::Vector2d offset_px = Eigen::Vector2d::Zero();  ///< from the projected point, x right, y down
  bool centered = true;           ///< centre the text on the point (else start at it)
};

/// Lines of text about a ball of the world (a region: its name, then its services). The renderer
/// places the block beside the ball's picture (below, above, right, left or at a corner), where it
/// overlaps no other block or free label, crosses no polyline that keeps labels off and stays inside the picture,
/// and covers as little of the other blocks' balls as it can (internal::place_label_blocks).
struct LabelBlock {
  geometry::Vec3 centre_W = geometry::Vec3::Zero();
  double radius_W = 0;             ///< m
  std::vector<std::string> lines;  ///< printable ASCII; the first is drawn 15 % larger
  Color color;
  double height_px = 15;           ///< cap height of the lines after the first
};

/// One line of the legend: a line sample, a filled patch or a marker, and its text.
struct LegendEntry {
  enum class Kind { kLine, kPatch, kMarker };
  std::string text;
  Color color;
  Kind kind = Kind::kLine;
  MarkerShape marker = MarkerShape::kCircle;
};

struct DrawScene {
  Color background{1, 1, 1};
  std::vector<MeshInstance> meshes;
  std::vector<Polyline> polylines;
  std::vector<Marker> markers;
  std::vector<Label> labels;
  std::vector<LabelBlock> label_blocks;
  std::string title;                ///< drawn centred at the top, empty for none
  std::vector<LegendEntry> legend;  ///< drawn in a box at the top right, empty for none
};

}  // namespace ferry::viz
