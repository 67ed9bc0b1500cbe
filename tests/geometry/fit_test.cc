#include "geometry/fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "common/errors.h"
#include "geometry/mesh.h"
#include "geometry/random_rotation.h"
#include "random_ellipsoids.h"

#include "support/scratch_folder.h"

namespace ferry::geometry {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path test_folder() {
  static const test::ScratchFolder folder("fit_test");
  return folder.path();
}

// A closed box mesh with outward-facing triangles, posed by X.
TriangleMesh box_mesh(const Vec3& half, const Pose& X = Pose::Identity()) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.push_back(X * Vec3((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 1 : -1) * half.z()));
  }
  // Faces as quads (counter-clockwise from outside), two triangles each.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.emplace_back(q[0], q[1], q[2]);
    mesh.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return mesh;
}

// A UV sphere of radius r: closed, outward triangles.
TriangleMesh sphere_mesh(double r, int rings, int segments) {
  TriangleMesh mesh;
  mesh.vertices.push_back(Vec3(0, 0, r));
  for (int i = 1; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      mesh.vertices.push_back(testing::surface_point(Ellipsoid::sphere(Vec3::Zero(), r), M_PI * i / rings,
                                                     2 * M_PI * j / segments));
    }
  }
  mesh.vertices.push_back(Vec3(0, 0, -r));
  const int south = static_cast<int>(mesh.vertices.size()) - 1;
  const auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) {
    mesh.triangles.emplace_back(0, ring(1, j), ring(1, j + 1));
    mesh.triangles.emplace_back(south, ring(rings - 1, j + 1), ring(rings - 1, j));
    for (int i = 1; i + 1 < rings; ++i) {
      mesh.triangles.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      mesh.triangles.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  return mesh;
}

std::string obj_text(const TriangleMesh& mesh) {
  std::ostringstream out;
  out.precision(17);
  for (const Vec3& v : mesh.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const Eigen::Vector3i& t : mesh.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return out.str();
}

std::string ascii_stl_text(const TriangleMesh& mesh) {
  std::ostringstream out;
  out.precision(17);
  out << "solid test\n";
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).normalized();
    out << " facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = mesh.vertices[t[k]];
      out << "   vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid test\n";
  return out.str();
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path path = test_folder() / name;
  std::ofstream(path) << text;
  return path;
}

std::vector<double> sorted(const Vec3& v) {
  std::vector<double> values{v.x(), v.y(), v.z()};
  std::sort(values.begin(), values.end());
  return values;
}

TEST(Fit, BoxGivesTheSqrt3ScaledBox) {
  std::mt19937_64 rng(1);
  const Vec3 half(0.1, 0.2, 0.35);
  const Pose X = uniform_random_pose(rng, 2.0);
  const TriangleMesh mesh = box_mesh(half, X);
  const EnclosingEllipsoid mvee = minimum_volume_enclosing_ellipsoid(mesh.vertices, "box");
  EXPECT_TRUE(mvee.converged);
  // For the 8 symmetric corners the uniform start weights are already optimal (every M_i = d + 1), so the
  // result is exact up to rounding: ~1e-15 m on 0.6 m; 1e-12 leaves room for the eigen decomposition.
  constexpr double kTolerance = 1e-12;
  const std::vector<double> axes = sorted(mvee.ellipsoid.semi_axes());
  const std::vector<double> expected = sorted(std::sqrt(3.0) * half);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(axes[i], expected[i], kTolerance);
  EXPECT_LT((mvee.ellipsoid.center() - X.translation()).norm(), kTolerance);
  EXPECT_NEAR(mvee.ellipsoid.rotation().determinant(), 1.0, 1e-12);  // orthonormal to rounding
  // Its principal axes are the box's axes.
  for (int i = 0; i < 3; ++i) {
    const Vec3 axis = mvee.ellipsoid.rotation().col(i);
    EXPECT_NEAR((X.linear().transpose() * axis).cwiseAbs().maxCoeff(), 1.0, 1e-12);
  }
  for (const Vec3& v : mesh.vertices) EXPECT_LE(mvee.ellipsoid.level(v), 0.0);
}

TEST(Fit, RegularTetrahedronGivesItsCircumsphere) {
  // The MVEE of a simplex is centred at its centroid and passes through its vertices (John's theorem):
  // for the regular tetrahedron, its circumsphere.
  const std::vector<Vec3> tetrahedron{Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)};
  const EnclosingEllipsoid mvee = minimum_volume_enclosing_ellipsoid(tetrahedron, "tetrahedron");
  EXPECT_TRUE(mvee.converged);
  // Uniform weights are optimal here too: exact to rounding.
  EXPECT_TRUE(mvee.ellipsoid.semi_axes().isApprox(Vec3::Constant(std::sqrt(3.0)), 1e-12));
  EXPECT_LT(mvee.ellipsoid.center().norm(), 1e-12);
}

TEST(Fit, RandomPointCloudsAreEnclosedByNearlyMinimalEllipsoids) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    // Points on the surface of a random ellipsoid E plus points inside it: E encloses them, so the MVEE
    // is no larger; 300 surface points bound it from below.
    const Ellipsoid e(Vec3(unit(rng), unit(rng), unit(rng)), uniform_random_rotation(rng),
                      Vec3(0.1 + unit(rng), 0.1 + unit(rng), 0.1 + unit(rng)));
    std::vector<Vec3> points = testing::random_surface_points(e, 300, rng);
    for (int i = 0; i < 100; ++i) {
      points.push_back(e.center() + e.rotation() * e.semi_axes().cwiseProduct(unit(rng) * testing::random_direction(rng)));
    }
    const EnclosingEllipsoid mvee = minimum_volume_enclosing_ellipsoid(points, "cloud " + std::to_string(k));
    ASSERT_TRUE(mvee.converged) << "cloud " << k << " gap " << mvee.certificate_gap;
    for (const Vec3& p : points) ASSERT_LE(mvee.ellipsoid.level(p), 0.0) << "cloud " << k;
    EXPECT_NEAR(mvee.ellipsoid.rotation().determinant(), 1.0, 1e-12) << "cloud " << k;
    // ε = 1e-7 puts the volume within (1 + ε(d+1)/d)^(d/2) − 1 ≈ 2e-7 of the optimum, which is ≤ vol(E).
    EXPECT_LE(mvee.ellipsoid.volume(), e.volume() * (1 + 1e-6)) << "cloud " << k;
    // 300 uniform directions leave no cap wider than ~0.3 rad uncovered; the MVEE cannot be much smaller.
    EXPECT_GE(mvee.ellipsoid.volume(), 0.8 * e.volume()) << "cloud " << k;
  }
}

TEST(Fit, RejectsFlatAndTinyPointSets) {
  const std::vector<Vec3> square{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.5, 0.5, 0)};
  try {
    minimum_volume_enclosing_ellipsoid(square, "square.obj");
    ADD_FAILURE() << "flat points accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("square.obj"));
    EXPECT_THAT(error.what(), HasSubstr("flat"));
  }
  EXPECT_THROW(minimum_volume_enclosing_ellipsoid({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, "three"), InputError);
}

TEST(Fit, LoadsObjAndAsciiStlAndMeasuresVolume) {
  const TriangleMesh box = box_mesh(Vec3(0.15, 0.15, 0.15));
  for (const fs::path& path : {write_file("box.obj", obj_text(box)), write_file("box.stl", ascii_stl_text(box))}) {
    const TriangleMesh loaded = load_mesh(path);
    EXPECT_EQ(loaded.vertices.size(), 8u) << path;  // STL repeats corners per facet: they are joined
    EXPECT_EQ(loaded.triangles.size(), 12u) << path;
    // The 0.3 m cube; assimp stores coordinates as float (relative rounding 6e-8, three factors per term).
    EXPECT_NEAR(mesh_volume(loaded), 0.027, 0.027 * 1e-6) << path;
    // K = 1 is exact: vol(MVEE)/vol(box) = (4/3)π(√3)³/8 = π√3/2.
    const MeshFit fit = fit_mesh(loaded, FitOptions{}, path.string());
    ASSERT_EQ(fit.ellipsoids.size(), 1u);
    EXPECT_TRUE(fit.union_volume_exact);
    EXPECT_NEAR(fit.over_approximation, M_PI * std::sqrt(3.0) / 2.0, 1e-12);
    EXPECT_LE(fit.worst_vertex_excess, 0.0);
    // Every corner is on the MVEE: the excess is 0 up to rounding of the level (~1e-15).
    EXPECT_GT(fit.worst_vertex_excess, -1e-12);
  }
  // Scaling mirrors nothing for positive factors and flips triangles for negative ones: the volume stays.
  EXPECT_NEAR(mesh_volume(load_mesh(test_folder() / "box.obj", Vec3(2, 1, 1))), 0.054, 0.054 * 1e-6);  // float
  EXPECT_NEAR(mesh_volume(load_mesh(test_folder() / "box.obj", Vec3(-1, 1, 1))), 0.027, 0.027 * 1e-6);
}

TEST(Fit, LoadsAsciiPly) {
  const TriangleMesh box = box_mesh(Vec3(0.5, 0.25, 0.125));
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& v : box.vertices) ply << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const Eigen::Vector3i& t : box.triangles) ply << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  const TriangleMesh loaded = load_mesh(write_file("box.ply", ply.str()));
  EXPECT_EQ(loaded.triangles.size(), 12u);
  EXPECT_NEAR(mesh_volume(loaded), 0.125, 1e-7);  // float coordinates: ~1e-7 relative
}

TEST(Fit, RejectsUnreadableEmptyAndFlatMeshes) {
  const auto expect_error = [](const fs::path& path, const std::string& problem) {
    try {
      fit_mesh(load_mesh(path), FitOptions{}, path.string());
      ADD_FAILURE() << path << " accepted";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(path.string()));
      EXPECT_THAT(error.what(), HasSubstr(problem));
    }
  };
  expect_error(test_folder() / "none.obj", "file not found");
  expect_error(write_file("garbage.stl", "this is not a mesh\x01\x02"), "cannot read mesh");
  expect_error(write_file("empty.obj", "# nothing\nv 0 0 0\n"), "");
  expect_error(write_file("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n"), "");
}

// Hostile sizes: a PLY header declaring more vertices than its bytes can hold is refused before
// assimp allocates them (10^9 took 11.8 GB), and K is bounded (the fit grows as K³).
TEST(Fit, RejectsHostileSizes) {
  const fs::path ply = write_file("billion.ply", "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\n"
                                                 "property float y\nproperty float z\nend_header\n0 0 0\n");
  try {
    load_mesh(ply);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("declares 1000000000 vertex elements, more than a file of"));
  }
  FitOptions options;
  options.ellipsoids = kMaxFitEllipsoids + 1;
  EXPECT_THROW(fit_mesh(box_mesh(Vec3(1, 1, 1)), options, "box"), InputError);
  options.ellipsoids = 1;
  options.volume_samples = kMaxVolumeSamples + 1;
  EXPECT_THROW(fit_mesh(box_mesh(Vec3(1, 1, 1)), options, "box"), InputError);
}

// Random points of the solid box are inside the union: the cut points make every part's hull cover the
// part of the solid on its side, not only the vertices.
void expect_solid_covered(const MeshFit& fit, const Vec3& half, const Pose& X, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int s = 0; s < 20000; ++s) {
    const Vec3 p = X * half.cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng)));
    bool inside = false;
    for (const FittedEllipsoid& e : fit.ellipsoids) inside |= e.ellipsoid.level(p) <= 1e-12;  // level rounding
    ASSERT_TRUE(inside) << "solid point " << p.transpose() << " outside the union of " << fit.ellipsoids.size();
  }
}

TEST(Fit, MoreEllipsoidsNeverGiveAWorseFactor) {
  std::mt19937_64 rng(8);
  const Vec3 half(0.5, 0.1, 0.05);  // a long bar, where splitting pays
  const Pose X = uniform_random_pose(rng, 1.0);
  const TriangleMesh bar = box_mesh(half, X);
  std::vector<double> factors;
  for (int k = 1; k <= 6; ++k) {
    FitOptions options;
    options.ellipsoids = k;
    options.volume_samples = 4000;  // standard error ~1% of the union: enough to rank cuts, and fast
    const MeshFit fit = fit_mesh(bar, options, "bar");
    SCOPED_TRACE(::testing::Message() << "K = " << k);
    EXPECT_LE(static_cast<int>(fit.ellipsoids.size()), k);
    if (!factors.empty()) {
      EXPECT_LE(fit.over_approximation, factors.back());
    }
    ASSERT_EQ(fit.factor_history.size(), fit.ellipsoids.size());
    for (std::size_t i = 1; i < fit.factor_history.size(); ++i) EXPECT_LE(fit.factor_history[i], fit.factor_history[i - 1]);
    EXPECT_LE(fit.worst_vertex_excess, 0.0);
    // A union covering the solid is at least its volume, up to the estimator's noise (4σ).
    EXPECT_GE(fit.over_approximation, 1.0 - 4.0 * fit.union_volume_standard_error / std::abs(fit.mesh_volume));
    for (const FittedEllipsoid& e : fit.ellipsoids) EXPECT_LE(e.worst_excess, 0.0);
    expect_solid_covered(fit, half, X, rng);
    factors.push_back(fit.over_approximation);
  }
  // Every box piece alone has the factor π√3/2 ≈ 2.72 of K = 1; the union gains only through overlaps,
  // so on the bar the gain is real but moderate (measured 2.72 → 2.04 at K = 6).
  EXPECT_LT(factors.back(), 0.8 * factors.front());
}

TEST(Fit, FallsBackWhenSplittingDoesNotHelp) {
  // For a sphere the single MVEE is nearly the sphere itself (factor ≈ 1); two halves cover more, so the
  // fit keeps one ellipsoid rather than report a worse factor.
  const TriangleMesh ball = sphere_mesh(1.0, 24, 48);
  FitOptions two;
  two.ellipsoids = 2;
  const MeshFit fit = fit_mesh(ball, two, "ball");
  FitOptions one;
  const MeshFit single = fit_mesh(ball, one, "ball");
  EXPECT_LE(fit.over_approximation, single.over_approximation);
  EXPECT_EQ(fit.ellipsoids.size(), 1u);
  EXPECT_EQ(fit.requested, 2);
}

TEST(Fit, UnionVolumeEstimator) {
  // Disjoint ellipsoids: the estimator is exact by construction (every N(x) = 1).
  const Ellipsoid a = Ellipsoid::sphere(Vec3::Zero(), 1.0), b = Ellipsoid::sphere(Vec3(3, 0, 0), 0.5);
  const UnionVolume disjoint = union_volume({a, b}, 1000, 3);
  EXPECT_NEAR(disjoint.volume, a.volume() + b.volume(), 1e-12);
  EXPECT_FALSE(disjoint.exact);
  // Two unit spheres with centres 1 apart: union = 2·(4π/3) − lens, lens = π(4r + d)(2r − d)²/12 = 5π/12.
  const UnionVolume overlap = union_volume({a, Ellipsoid::sphere(Vec3(1, 0, 0), 1.0)}, 20000, 3);
  const double exact = 8.0 * M_PI / 3.0 - 5.0 * M_PI / 12.0;
  EXPECT_NEAR(overlap.volume, exact, 5.0 * overlap.standard_error);  // 5σ of the seeded estimate
  EXPECT_LT(overlap.standard_error, 0.01 * exact);
  EXPECT_TRUE(union_volume({a}, 10, 3).exact);
}

}  // namespace
}  // namespace ferry::geometry
