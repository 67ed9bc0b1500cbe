#pragma once
// Triangle meshes read from files (OBJ, STL, PLY, glTF, DAE, … through assimp), their volume and
// convex hull: the input of the ellipsoid fit of geometry/fit.h.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/ellipsoid.h"

namespace ferry::geometry {

struct TriangleMesh {
  std::vector<Vec3> vertices;                 ///< unique vertex positions (in m)
  std::vector<Eigen::Vector3i> triangles;     ///< vertex indices, counter-clockwise seen from outside
};

/// Loads every mesh of the file's scene, with the node transforms applied and scaled per axis by
/// `scale` (URDF <mesh scale>). Faces are triangulated and identical vertices joined; points and lines
/// are dropped. Throws ferry::InputError naming the file when it cannot be read, holds no triangles, or
/// has non-finite coordinates.
TriangleMesh load_mesh(const std::filesystem::path& path, const Vec3& scale = Vec3::Ones());

/// Signed enclosed volume by the divergence theorem, Σ v0·(v1 × v2)/6 over the triangles (in m³).
/// Exact for a closed, consistently oriented mesh: positive when the triangles face outwards.
double mesh_volume(const TriangleMesh& mesh);

/// The vertices of the convex hull of `points` (qhull), in input order. Throws ferry::InputError if
/// fewer than 4 points are given or they are coplanar (no hull of positive volume); `what` names the
/// points in that message (e.g. the mesh file).
std::vector<Vec3> convex_hull_vertices(const std::vector<Vec3>& points, const std::string& what);

}  // namespace ferry::geometry
