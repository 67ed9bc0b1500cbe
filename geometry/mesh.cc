#include "geometry/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <stdio.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <assimp/Importer.hpp>
#include <map>
#include <memory>
#include <tuple>

#include "common/errors.h"
#include "common/read_file.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace ferry::geometry {

void require_plausible_mesh_file(const std::filesystem::path& path) {
  require_input_file(path, "mesh", kMaxMeshFileBytes);
  const std::uintmax_t size = std::filesystem::file_size(path);
  // A PLY header declares its element counts, which assimp allocates before it reads a vertex (a
  // 202-byte file declaring 10^9 vertices took 11.8 GB). Every element of a real PLY file takes at
  // least one byte, ASCII or binary, so the declared counts cannot add up to more than the file size.
  std::ifstream stream(path, std::ios::binary);
  std::string line;
  if (!std::getline(stream, line) || line.rfind("ply", 0) != 0) return;
  std::uintmax_t declared = 0;
  for (int lines = 0; lines < 10000 && std::getline(stream, line) && line.rfind("end_header", 0) != 0; ++lines) {
    std::istringstream words(line);
    std::string keyword, element;
    double count = 0;
    if (!(words >> keyword >> element >> count) || keyword != "element") continue;
    require_input(count >= 0 && count <= static_cast<double>(size) - static_cast<double>(declared),
                  path.string() + ": the PLY header declares " + full_precision(count) + " " + element + " elements, more than " +
                      "a file of " + std::to_string(size) + " bytes can hold");
    declared += static_cast<std::uintmax_t>(count);
  }
}

TriangleMesh load_mesh(const std::filesystem::path& path, const Vec3& scale) {
  const std::string file = path.string();
  require_plausible_mesh_file(path);
  require_input(scale.allFinite() && (scale.array() != 0).all(),
                file + ": mesh scale must be finite and non-zero per axis");
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // No aiProcess_JoinIdenticalVertices: its spatial sort compares positions, and a NaN coordinate
  // broke it (a NaN vertex of a binary STL was merged into a finite one, i.e. silently dropped).
  // Vertices are joined below, after each one is checked to be finite.
  const aiScene* scene = importer.ReadFile(
      file, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_PreTransformVertices | aiProcess_DropNormals);
  if (scene == nullptr) throw InputError(file + ": cannot read mesh: " + importer.GetErrorString());
  require_input((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) == 0, file + ": the mesh file is incomplete");
  std::uint64_t num_vertices = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) num_vertices += scene->mMeshes[m]->mNumVertices;
  require_input(num_vertices <= kMaxMeshVertices, file + ": " + std::to_string(num_vertices) + " vertices, at most " +
                                                       std::to_string(kMaxMeshVertices) + " are supported");

  // One vertex per position (across the meshes of the scene too), which the volume and the hull do
  // not need but a reader expects.
  TriangleMesh mesh;
  std::map<std::tuple<double, double, double>, int> index_of_position;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& part = *scene->mMeshes[m];
    std::vector<int> index(part.mNumVertices);
    for (unsigned v = 0; v < part.mNumVertices; ++v) {
      const aiVector3D& a = part.mVertices[v];
      const Vec3 p = scale.cwiseProduct(Vec3(a.x, a.y, a.z));
      require_input(p.allFinite(), file + ": mesh vertex " + std::to_string(v) + " is not finite");
      const auto [it, inserted] =
          index_of_position.emplace(std::make_tuple(p.x(), p.y(), p.z()), static_cast<int>(mesh.vertices.size()));
      if (inserted) mesh.vertices.push_back(p);
      index[v] = it->second;
    }
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines, removed above; defensive
      mesh.triangles.emplace_back(index[face.mIndices[0]], index[face.mIndices[1]], index[face.mIndices[2]]);
    }
  }
  require_input(!mesh.triangles.empty(), file + ": the mesh has no triangles");
  // A negative scale mirrors the mesh: flip the triangles so that they still face outwards.
  if (scale.prod() < 0) {
    for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  return mesh;
}

double mesh_volume(const TriangleMesh& mesh) {
  double six_volume = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    six_volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  return six_volume / 6.0;
}

namespace {

// Qhull writes its diagnostics to a FILE*; an in-memory stream turns them into the InputError text.
class MessageStream {
 public:
  MessageStream() : file_(open_memstream(&buffer_, &size_)) {}
  ~MessageStream() {
    if (file_) fclose(file_);
    free(buffer_);
  }
  MessageStream(const MessageStream&) = delete;
  MessageStream& operator=(const MessageStream&) = delete;
  FILE* file() const { return file_; }
  std::string text() {
    if (file_) fflush(file_);
    return buffer_ ? std::string(buffer_, size_) : std::string();
  }

 private:
  char* buffer_ = nullptr;
  size_t size_ = 0;
  FILE* file_;
};

}  // namespace

std::vector<Vec3> convex_hull_vertices(const std::vector<Vec3>& points, const std::string& what) {
  require_input(points.size() >= 4, what + ": a convex hull of positive volume needs at least 4 points (got " +
                                        std::to_string(points.size()) + ")");
  // Coplanar (or collinear) points have no hull of positive volume; detect it before qhull does, with the
  // singular values of the centred points relative to the largest (1e-9: far above rounding of ~1e-16,
  // far below any real part's thickness ratio).
  Eigen::Matrix<double, 3, Eigen::Dynamic> centred(3, points.size());
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) centred.col(i) = points[i] - mean;
  const Vec3 singular = Eigen::JacobiSVD<Eigen::Matrix<double, 3, Eigen::Dynamic>>(centred).singularValues();
  require_input(singular[2] > 1e-9 * singular[0],
                what + ": the points are flat (coplanar or collinear), so they enclose no volume");

  std::vector<coordT> coordinates(3 * points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) coordinates[3 * i + k] = points[i][k];
  }
  MessageStream messages;
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, messages.file());
  char options[] = "qhull";
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(), False, options,
                                     nullptr, messages.file());
  std::vector<Vec3> hull;
  if (exit_code == 0) {
    std::vector<int> ids;
    vertexT* vertex;
    FORALLvertices { ids.push_back(qh_pointid(qh, vertex->point)); }
    std::sort(ids.begin(), ids.end());
    for (int id : ids) hull.push_back(points[id]);
  }
  qh_freeqhull(qh, !qh_ALL);
  int long_blocks = 0, long_bytes = 0;
  qh_memfreeshort(qh, &long_blocks, &long_bytes);
  require_input(exit_code == 0, what + ": qhull failed to build the convex hull: " + messages.text());
  return hull;
}

}  // namespace ferry::geometry
