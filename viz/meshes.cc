// Primitive meshes generated in code, and mesh files loaded with assimp.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <map>
#include <mutex>

#include "common/errors.h"
#include "geometry/mesh.h"
#include "viz/draw_scene.h"

namespace ferry::viz {
namespace {

constexpr float kPi = 3.14159265358979f;

std::uint32_t add_vertex(TriangleMesh& mesh, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  mesh.positions.push_back(p);
  mesh.normals.push_back(n);
  return static_cast<std::uint32_t>(mesh.positions.size() - 1);
}

void add_triangle(TriangleMesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

// Latitude–longitude sphere; 48 × 24 facets keep the silhouette smooth at 2× supersampling.
TriangleMesh make_sphere(int slices = 48, int stacks = 24) {
  TriangleMesh mesh;
  for (int i = 0; i <= stacks; ++i) {
    const float theta = kPi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const float phi = 2 * kPi * j / slices;
      const Eigen::Vector3f n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      add_vertex(mesh, n, n);
    }
  }
  const int row = slices + 1;
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = i * row + j, b = a + row;
      add_triangle(mesh, a, b, a + 1);
      add_triangle(mesh, a + 1, b, b + 1);
    }
  }
  return mesh;
}

TriangleMesh make_box() {
  TriangleMesh mesh;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = static_cast<float>(sign);
      const Eigen::Vector3f u = Eigen::Vector3f::Unit((axis + 1) % 3) * 0.5f;
      const Eigen::Vector3f v = Eigen::Vector3f::Unit((axis + 2) % 3) * 0.5f;
      const Eigen::Vector3f c = n * 0.5f;
      const std::uint32_t a = add_vertex(mesh, c - u - v, n), b = add_vertex(mesh, c + u - v, n);
      const std::uint32_t d = add_vertex(mesh, c + u + v, n), e = add_vertex(mesh, c - u + v, n);
      // u × v = n for the cyclic axis order, so (a, b, d) is counter-clockwise seen along −n.
      if (sign > 0) {
        add_triangle(mesh, a, b, d);
        add_triangle(mesh, a, d, e);
      } else {
        add_triangle(mesh, a, d, b);
        add_triangle(mesh, a, e, d);
      }
    }
  }
  return mesh;
}

void add_disc(TriangleMesh& mesh, float z, float facing, int slices) {
  const Eigen::Vector3f n(0, 0, facing);
  const std::uint32_t centre = add_vertex(mesh, Eigen::Vector3f(0, 0, z), n);
  const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size());
  for (int j = 0; j <= slices; ++j) {
    const float phi = 2 * kPi * j / slices;
    add_vertex(mesh, Eigen::Vector3f(std::cos(phi), std::sin(phi), z), n);
  }
  for (int j = 0; j < slices; ++j) {
    if (facing > 0) add_triangle(mesh, centre, first + j, first + j + 1);
    else add_triangle(mesh, centre, first + j + 1, first + j);
  }
}

TriangleMesh make_cylinder(int slices = 48) {
  TriangleMesh mesh;
  const std::uint32_t first = 0;
  for (int j = 0; j <= slices; ++j) {
    const float phi = 2 * kPi * j / slices;
    const Eigen::Vector3f n(std::cos(phi), std::sin(phi), 0);
    add_vertex(mesh, n + Eigen::Vector3f(0, 0, -0.5f), n);
    add_vertex(mesh, n + Eigen::Vector3f(0, 0, 0.5f), n);
  }
  for (int j = 0; j < slices; ++j) {
    const std::uint32_t a = first + 2 * j;
    add_triangle(mesh, a, a + 2, a + 1);
    add_triangle(mesh, a + 1, a + 2, a + 3);
  }
  add_disc(mesh, 0.5f, 1, slices);
  add_disc(mesh, -0.5f, -1, slices);
  return mesh;
}

TriangleMesh make_disc(int slices = 128) {
  TriangleMesh mesh;
  add_disc(mesh, 0, 1, slices);
  return mesh;
}

}  // namespace

MeshPtr unit_sphere() {
  static const MeshPtr mesh = std::make_shared<const TriangleMesh>(make_sphere());
  return mesh;
}
MeshPtr unit_box() {
  static const MeshPtr mesh = std::make_shared<const TriangleMesh>(make_box());
  return mesh;
}
MeshPtr unit_cylinder() {
  static const MeshPtr mesh = std::make_shared<const TriangleMesh>(make_cylinder());
  return mesh;
}
MeshPtr unit_disc() {
  static const MeshPtr mesh = std::make_shared<const TriangleMesh>(make_disc());
  return mesh;
}

MeshPtr load_mesh(const std::filesystem::path& path) {
  // Files are loaded once per process: scenarios reuse one mesh for many agents.
  static std::mutex mutex;
  static std::map<std::filesystem::path, MeshPtr> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto found = cache.find(path); found != cache.end()) return found->second;

  geometry::require_plausible_mesh_file(path);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                         aiProcess_PreTransformVertices);
  require_input(scene != nullptr && scene->mNumMeshes > 0,
                path.string() + ": cannot load mesh (" + importer.GetErrorString() + ")");
  auto mesh = std::make_shared<TriangleMesh>();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const auto base = static_cast<std::uint32_t>(mesh->positions.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      const aiVector3D n = part->HasNormals() ? part->mNormals[v] : aiVector3D(0, 0, 1);
      mesh->positions.emplace_back(p.x, p.y, p.z);
      mesh->normals.emplace_back(n.x, n.y, n.z);
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left over after triangulation
      for (unsigned k = 0; k < 3; ++k) mesh->indices.push_back(base + face.mIndices[k]);
    }
  }
  require_input(!mesh->indices.empty(), path.string() + ": mesh has no triangles");
  cache[path] = mesh;
  return mesh;
}

}  // namespace ferry::viz
