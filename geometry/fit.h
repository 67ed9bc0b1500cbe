#pragma once
// Enclosing ellipsoids for meshes: the minimum-volume enclosing ellipsoid (MVEE) of a point set by
// Khachiyan's algorithm with Todd–Yildirim away steps (docs/math.md §4.5), and the covering of a mesh by K
// ellipsoids through recursive splitting. Every rigid body of the paper is a union of ellipsoids (Sec. 3);
// this is how a mesh becomes one.
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/ellipsoid.h"
#include "geometry/mesh.h"

namespace ferry::geometry {

struct EnclosingEllipsoid {
  Ellipsoid ellipsoid;
  /// max_i M_i / (d + 1) − 1 at the last iterate (dimensionless, ≥ 0); the certificate: the MVEE's volume
  /// is at least (1 + gap)^(−d/2) times this ellipsoid's volume before the final rescaling.
  double certificate_gap = 0;
  int iterations = 0;
  bool converged = false;  ///< the gap reached the requested tolerance within the iteration budget
};

/// The (1 + ε)-approximate minimum-volume ellipsoid enclosing `points` (in m), computed on their convex
/// hull. It stops when max_i M_i ≤ (1 + ε)(d + 1) and then rescales so that every point satisfies
/// (p − c)ᵀ A (p − c) ≤ 1 exactly (checked with Ellipsoid::level); the rotation is proper (det +1).
/// Throws ferry::InputError (naming `what`) if the points are fewer than 4 or flat.
EnclosingEllipsoid minimum_volume_enclosing_ellipsoid(const std::vector<Vec3>& points, const std::string& what,
                                                      double epsilon = 1e-7, int max_iterations = 100000);

struct UnionVolume {
  double volume = 0;          ///< m³
  double standard_error = 0;  ///< m³; 0 when exact
  bool exact = true;
};

/// Volume of a union of ellipsoids. One ellipsoid: exact. Several: seeded Monte Carlo,
/// vol(∪E_k) = Σ_k vol(E_k) · E[1/N(x)] for x uniform in E_k, N(x) the number of ellipsoids containing x,
/// with `samples_per_ellipsoid` samples in each; the estimate is exact when no two ellipsoids overlap, and
/// the same seed gives the same samples for every candidate compared (common random numbers).
UnionVolume union_volume(const std::vector<Ellipsoid>& ellipsoids, int samples_per_ellipsoid, std::uint64_t seed);

/// Bounds of FitOptions: each greedy split tries every cut of every part and estimates the union of
/// up to K ellipsoids by volume_samples samples each, so one fit costs about K³ · cuts · samples
/// ellipsoid tests (docs/robustness.md, "Limits").
inline constexpr int kMaxFitEllipsoids = 16;
inline constexpr int kMaxVolumeSamples = 1000000;

struct FitOptions {
  int ellipsoids = 1;              ///< requested number K ≥ 1
  double epsilon = 1e-7;           ///< Khachiyan certificate tolerance
  int volume_samples = 20000;      ///< Monte Carlo samples per ellipsoid for the union volume (K > 1)
  std::uint64_t seed = 1;          ///< seed of the Monte Carlo union volume
};

struct FittedEllipsoid {
  Ellipsoid ellipsoid;
  int num_points = 0;        ///< points of its part (vertices and cut points) it encloses
  double volume = 0;         ///< m³
  double worst_excess = 0;   ///< max over its part's points of Ellipsoid::level (≤ 0: all enclosed)
};

struct MeshFit {
  std::vector<FittedEllipsoid> ellipsoids;
  int requested = 1;             ///< K asked for; ellipsoids.size() is smaller when no split helped
  double mesh_volume = 0;        ///< divergence theorem (m³)
  double union_volume = 0;       ///< volume of the union of the ellipsoids (m³)
  bool union_volume_exact = true;     ///< exact for one ellipsoid; else seeded Monte Carlo
  double union_volume_standard_error = 0;  ///< m³, 0 when exact
  double over_approximation = 0;  ///< union_volume / |mesh_volume| (≥ 1 for a closed mesh)
  /// max over the mesh's triangle corners of the min over ellipsoids of Ellipsoid::level: ≤ 0 when every vertex lies
  /// in the union (dimensionless).
  double worst_vertex_excess = 0;
  /// Over-approximation factor after each accepted split: history[k − 1] for k ellipsoids; never increases.
  std::vector<double> factor_history;
};

/// Covers the mesh by up to K ellipsoids. K = 1: the MVEE of all vertices. K > 1: greedy refinement;
/// each step tries, for every part, cuts through its area-weighted centroid across each of its three
/// principal axes and along its three dominant face orientations (triangles are clipped, cut points go to both sides, so every part's hull contains the
/// part of the solid on its side and the union contains the whole solid of a closed mesh), fits each new
/// part, and keeps the cut with the smallest union volume. When no cut reduces the union volume the
/// refinement stops with fewer ellipsoids, so more ellipsoids never give a worse factor. `what` names the
/// mesh in error messages.
MeshFit fit_mesh(const TriangleMesh& mesh, const FitOptions& options, const std::string& what);

}  // namespace ferry::geometry
