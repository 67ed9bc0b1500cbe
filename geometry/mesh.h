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

/// The most vertices a mesh file may hold (all its meshes together, identical ones joined). The
/// fit's cost grows with the hull's vertex count: a mesh whose vertices all lie on its hull (a
/// sphere) took 32 s at 20,000 vertices and 116 s at 60,000 on the 2-core machine.
inline constexpr unsigned kMaxMeshVertices = 20000;

/// Refuses, before assimp reads it, a path that is not a regular file of at most kMaxMeshFileBytes
/// (common/read_file.h) and a PLY whose header declares more elements than its size can hold. Every
/// mesh reader calls it (geometry here, the renderer's in viz/).
void require_plausible_mesh_file(const std::filesystem::path& path);

/// Loads every mesh of the file's scene, with the node transforms applied and scaled per axis by
/// `scale` (URDF <mesh scale>). Faces are triangulated and identical vertices joined; points and lines
/// are dropped. Throws ferry::InputError naming the file when it cannot be read, holds no triangles,
/// more than kMaxMeshVertices vertices, or has non-finite coordinates.
TriangleMesh load_mesh(const std::filesystem::path& path, const Vec3& scale = Vec3::Ones());

/// Signed enclosed volume by the divergence theorem, Σ v0·(v1 × v2)/6 over the triangles (in m³).
/// Exact for a closed, consistently oriented mesh: positive when the triangles face outwards.
double mesh_volume(const TriangleMesh& mesh);

/// The vertices of the convex hull of `points` (qhull), in input order. Throws ferry::InputError if
/// fewer than 4 points are given or they are coplanar (no hull of positive volume); `what` names the
/// points in that message (e.g. the mesh file).
std::vector<Vec3> convex_hull_vertices(const std::vector<Vec3>& points, const std::string& what);

}  // namespace ferry::geometry
