#include "geometry/fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <tuple>

#include "common/errors.h"

namespace ferry::geometry {
namespace {

constexpr int kDimension = 3;
constexpr double kLift = kDimension + 1;  // d + 1 in Khachiyan's algorithm

// Khachiyan's algorithm with Todd–Yildirim away steps on lifted points z_i = [p_i; 1] (docs/math.md §4.5).
// M_i = z_iᵀ X⁻¹ z_i with X = Σ u_i z_i z_iᵀ; the weights u are optimal when max M_i = d + 1. Each step
// moves weight towards the point with the largest M (Khachiyan) or away from the weighted point with the
// smallest M (Todd–Yildirim), whichever is further from optimal; X⁻¹ and M follow by rank-one updates.
// `points` are normalized (centred, unit RMS radius) so that X is well conditioned.
struct KhachiyanResult {
  Eigen::VectorXd weights;
  double gap = 0;
  int iterations = 0;
  bool converged = false;
};

KhachiyanResult khachiyan(const Eigen::Matrix<double, 4, Eigen::Dynamic>& Z, double epsilon, int max_iterations) {
  const int m = static_cast<int>(Z.cols());
  KhachiyanResult result;
  Eigen::VectorXd& u = result.weights;
  u = Eigen::VectorXd::Constant(m, 1.0 / m);
  Eigen::Matrix4d X_inverse;
  Eigen::VectorXd M(m);
  // Recomputing from u removes the drift of the rank-one updates.
  const auto refresh = [&] {
    const Eigen::Matrix4d X = Z * u.asDiagonal() * Z.transpose();
    X_inverse = X.ldlt().solve(Eigen::Matrix4d::Identity());
    M = (Z.array() * (X_inverse * Z).array()).colwise().sum().transpose();
  };
  constexpr int kRefreshPeriod = 64;
  refresh();
  for (;;) {
    int j_plus = 0;
    result.gap = M.maxCoeff(&j_plus) / kLift - 1.0;
    if (result.gap <= epsilon) {
      refresh();
      result.gap = M.maxCoeff(&j_plus) / kLift - 1.0;
      if (result.gap <= epsilon) {
        result.converged = true;
        return result;
      }
    }
    if (result.iterations >= max_iterations) return result;

    int j_minus = -1;
    for (int i = 0; i < m; ++i) {
      if (u[i] > 0 && (j_minus < 0 || M[i] < M[j_minus])) j_minus = i;
    }
    const double away_gap = 1.0 - M[j_minus] / kLift;
    int j = j_plus;
    double alpha = 0;
    if (result.gap >= away_gap || u[j_minus] >= 1.0 || M[j_minus] - 1.0 <= 1e-12) {
      alpha = (M[j] - kLift) / (kLift * (M[j] - 1.0));
    } else {
      j = j_minus;
      // Negative step; at the bound the point's weight drops to exactly zero.
      const double drop = -u[j] / (1.0 - u[j]);
      alpha = std::max((M[j] - kLift) / (kLift * (M[j] - 1.0)), drop);
    }
    const Eigen::Vector4d v = X_inverse * Z.col(j);
    const Eigen::VectorXd w = Z.transpose() * v;
    const double denominator = (1.0 - alpha) + alpha * M[j];
    M = (M - (alpha / denominator) * w.cwiseAbs2()) / (1.0 - alpha);
    X_inverse = (X_inverse - (alpha / denominator) * v * v.transpose()) / (1.0 - alpha);
    u *= (1.0 - alpha);
    u[j] += alpha;
    if (u[j] < 0) u[j] = 0;  // a drop step's rounding
    ++result.iterations;
    if (result.iterations % kRefreshPeriod == 0) refresh();
  }
}

// Grows the semi-axes until Ellipsoid::level ≤ 0 at every point: the rescaling of docs/math.md §4.5 is exact
// in real arithmetic, this makes it exact in floating point too (one pass in practice).
Ellipsoid enclose_exactly(const Ellipsoid& e, const std::vector<Vec3>& points) {
  Ellipsoid result = e;
  for (;;) {
    double worst = -std::numeric_limits<double>::infinity();
    for (const Vec3& p : points) worst = std::max(worst, result.level(p));
    if (worst <= 0) return result;
    const double growth = std::sqrt(1.0 + worst) * (1.0 + 4.0 * std::numeric_limits<double>::epsilon());
    result = Ellipsoid(result.center(), result.rotation(), growth * result.semi_axes());
  }
}

}  // namespace

EnclosingEllipsoid minimum_volume_enclosing_ellipsoid(const std::vector<Vec3>& points, const std::string& what,
                                                      double epsilon, int max_iterations) {
  require_input(std::isfinite(epsilon) && epsilon > 0,
                what + ": MVEE tolerance must be > 0 (got " + full_precision(epsilon) + ")");
  const std::vector<Vec3> hull = convex_hull_vertices(points, what);
  const int m = static_cast<int>(hull.size());

  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : hull) mean += p;
  mean /= m;
  double scale = 0;
  for (const Vec3& p : hull) scale += (p - mean).squaredNorm();
  scale = std::sqrt(scale / m);
  Eigen::Matrix<double, 4, Eigen::Dynamic> Z(4, m);
  for (int i = 0; i < m; ++i) Z.col(i) << (hull[i] - mean) / scale, 1.0;

  const KhachiyanResult weights = khachiyan(Z, epsilon, max_iterations);
  const Eigen::VectorXd& u = weights.weights;
  // c = Σ u_i p_i and A = S⁻¹/d with S = Σ u_i p_i p_iᵀ − c cᵀ (normalized coordinates).
  const Vec3 c = Z.topRows<3>() * u;
  const Mat3 S = Z.topRows<3>() * u.asDiagonal() * Z.topRows<3>().transpose() - c * c.transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(S);
  Mat3 rotation = eigen.eigenvectors();
  if (rotation.determinant() < 0) rotation.col(2) = -rotation.col(2);  // a proper rotation, det +1
  Vec3 semi_axes = (kDimension * eigen.eigenvalues().array()).sqrt().matrix();
  // Exact final rescaling A ← A / max_i (p_i − c)ᵀ A (p_i − c): the ellipsoid then touches its farthest point.
  double largest = 0;
  for (int i = 0; i < m; ++i) {
    const Vec3 local = rotation.transpose() * (Z.col(i).head<3>() - c);
    largest = std::max(largest, local.cwiseQuotient(semi_axes).squaredNorm());
  }
  semi_axes *= std::sqrt(largest);
  const Ellipsoid fitted(mean + scale * c, rotation, scale * semi_axes);
  return EnclosingEllipsoid{enclose_exactly(fitted, points), weights.gap, weights.iterations, weights.converged};
}

namespace {

using Triangle = std::array<Vec3, 3>;

// A piece of the mesh surface and its fitted ellipsoid.
struct Part {
  std::vector<Triangle> triangles;
  std::vector<Vec3> points;  // distinct triangle corners
  FittedEllipsoid fit;
};

std::vector<Vec3> distinct_corners(const std::vector<Triangle>& triangles) {
  std::vector<Vec3> points;
  points.reserve(3 * triangles.size());
  for (const Triangle& t : triangles) points.insert(points.end(), t.begin(), t.end());
  const auto key = [](const Vec3& p) { return std::make_tuple(p.x(), p.y(), p.z()); };
  std::sort(points.begin(), points.end(), [&](const Vec3& a, const Vec3& b) { return key(a) < key(b); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

double max_level(const Ellipsoid& e, const std::vector<Vec3>& points) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const Vec3& p : points) worst = std::max(worst, e.level(p));
  return worst;
}

Part make_part(std::vector<Triangle> triangles, const FitOptions& options, const std::string& what) {
  std::vector<Vec3> points = distinct_corners(triangles);
  const Ellipsoid e = minimum_volume_enclosing_ellipsoid(points, what, options.epsilon).ellipsoid;
  FittedEllipsoid fit{e, static_cast<int>(points.size()), e.volume(), max_level(e, points)};
  return Part{std::move(triangles), std::move(points), std::move(fit)};
}

// Keeps the part of a triangle on one side of the plane n·x = offset (side +1: n·x ≥ offset), as a fan of
// triangles (Sutherland–Hodgman for a single plane). Corners on the plane belong to both sides.
void clip_triangle(const Triangle& t, const Vec3& n, double offset, int side, std::vector<Triangle>& out) {
  std::array<double, 3> s;
  for (int i = 0; i < 3; ++i) s[i] = side * (n.dot(t[i]) - offset);
  std::vector<Vec3> polygon;
  for (int i = 0; i < 3; ++i) {
    const int next = (i + 1) % 3;
    if (s[i] >= 0) polygon.push_back(t[i]);
    if ((s[i] > 0 && s[next] < 0) || (s[i] < 0 && s[next] > 0)) {
      polygon.push_back(t[i] + (s[i] / (s[i] - s[next])) * (t[next] - t[i]));
    }
  }
  for (std::size_t k = 2; k < polygon.size(); ++k) out.push_back({polygon[0], polygon[k - 1], polygon[k]});
}

double triangle_area(const Triangle& t) { return 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm(); }

// Candidate cut normals of a part: the principal axes of the area-weighted spread of its triangle
// centroids (the cut across the longest extent), and the three face orientations covering the most area.
// The latter matter for box-like parts, whose spread is isotropic and whose faces give the natural cuts.
std::vector<Vec3> cut_normals(const Part& part, const Vec3& centroid) {
  Mat3 spread = Mat3::Zero();
  std::map<std::tuple<long long, long long, long long>, std::pair<double, Vec3>> area_of_orientation;
  for (const Triangle& t : part.triangles) {
    const double a = triangle_area(t);
    const Vec3 d = (t[0] + t[1] + t[2]) / 3.0 - centroid;
    spread += a * d * d.transpose();
    if (a <= 0) continue;
    Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    // n and −n give the same cut; orientations equal to 1e-6 are grouped.
    const int sign_axis = n.cwiseAbs().maxCoeff() == std::abs(n.x()) ? 0 : (n.cwiseAbs().maxCoeff() == std::abs(n.y()) ? 1 : 2);
    if (n[sign_axis] < 0) n = -n;
    const auto key = std::make_tuple(std::llround(n.x() * 1e6), std::llround(n.y() * 1e6), std::llround(n.z() * 1e6));
    auto& entry = area_of_orientation[key];
    entry.first += a;
    entry.second = n;
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> axes(spread);
  std::vector<Vec3> normals{axes.eigenvectors().col(2), axes.eigenvectors().col(1), axes.eigenvectors().col(0)};
  std::vector<std::pair<double, Vec3>> orientations;
  for (const auto& entry : area_of_orientation) orientations.push_back(entry.second);
  const std::size_t count = std::min<std::size_t>(3, orientations.size());
  std::partial_sort(orientations.begin(), orientations.begin() + static_cast<std::ptrdiff_t>(count),
                    orientations.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; i < count; ++i) normals.push_back(orientations[i].second);
  return normals;
}

// The candidate cuts of a part, each through its area-weighted centroid. A cut that leaves a side empty
// or flat is skipped.
std::vector<std::pair<Part, Part>> candidate_splits(const Part& part, const FitOptions& options,
                                                    const std::string& what) {
  double area = 0;
  Vec3 centroid = Vec3::Zero();
  for (const Triangle& t : part.triangles) {
    const double a = triangle_area(t);
    area += a;
    centroid += a * (t[0] + t[1] + t[2]) / 3.0;
  }
  if (area <= 0) return {};
  centroid /= area;
  std::vector<std::pair<Part, Part>> splits;
  for (const Vec3& n : cut_normals(part, centroid)) {
    const double offset = n.dot(centroid);
    std::vector<Triangle> positive, negative;
    for (const Triangle& t : part.triangles) {
      clip_triangle(t, n, offset, +1, positive);
      clip_triangle(t, n, offset, -1, negative);
    }
    if (positive.empty() || negative.empty()) continue;
    try {
      splits.emplace_back(make_part(std::move(positive), options, what),
                          make_part(std::move(negative), options, what));
    } catch (const InputError&) {
      // One side is flat (e.g. a single face): this cut cannot be fitted; the others may be.
    }
  }
  return splits;
}

std::vector<Ellipsoid> ellipsoids_of(const std::vector<Part>& parts) {
  std::vector<Ellipsoid> result;
  for (const Part& part : parts) result.push_back(part.fit.ellipsoid);
  return result;
}

}  // namespace

UnionVolume union_volume(const std::vector<Ellipsoid>& ellipsoids, int samples_per_ellipsoid, std::uint64_t seed) {
  require_input(samples_per_ellipsoid >= 1, "union_volume: samples_per_ellipsoid must be >= 1 (got " +
                                                std::to_string(samples_per_ellipsoid) + ")");
  if (ellipsoids.empty()) return {0.0, 0.0, true};
  if (ellipsoids.size() == 1) return {ellipsoids.front().volume(), 0.0, true};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  UnionVolume estimate{0.0, 0.0, false};
  double variance = 0;
  for (std::size_t k = 0; k < ellipsoids.size(); ++k) {
    const Ellipsoid& e = ellipsoids[k];
    double sum = 0, sum2 = 0;
    for (int s = 0; s < samples_per_ellipsoid; ++s) {
      // Uniform in the unit ball (uniform direction, radius with density ∝ r²), mapped onto E_k.
      Vec3 direction;
      do {
        direction = Vec3(gaussian(rng), gaussian(rng), gaussian(rng));
      } while (direction.squaredNorm() < 1e-24);
      const Vec3 x = e.center() + e.rotation() * e.semi_axes().cwiseProduct(
                                                     std::cbrt(unit(rng)) * direction.normalized());
      int containing = 1;  // E_k itself, whatever the rounding of x says
      for (std::size_t other = 0; other < ellipsoids.size(); ++other) {
        if (other != k && ellipsoids[other].level(x) <= 0) ++containing;
      }
      const double value = 1.0 / containing;
      sum += value;
      sum2 += value * value;
    }
    const double n = samples_per_ellipsoid;
    const double mean = sum / n;
    estimate.volume += e.volume() * mean;
    variance += e.volume() * e.volume() * std::max(0.0, sum2 / n - mean * mean) / n;
  }
  estimate.standard_error = std::sqrt(variance);
  return estimate;
}

MeshFit fit_mesh(const TriangleMesh& mesh, const FitOptions& options, const std::string& what) {
  require_input(options.ellipsoids >= 1 && options.ellipsoids <= kMaxFitEllipsoids,
                what + ": the number of ellipsoids must be between 1 and " + std::to_string(kMaxFitEllipsoids) +
                    " (got " + std::to_string(options.ellipsoids) + ")");
  require_input(options.volume_samples >= 100 && options.volume_samples <= kMaxVolumeSamples,
                what + ": volume_samples must be between 100 and " + std::to_string(kMaxVolumeSamples) + " (got " +
                    std::to_string(options.volume_samples) + ")");
  require_input(!mesh.triangles.empty(), what + ": the mesh has no triangles");
  std::vector<Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    triangles.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
  }

  MeshFit fit;
  fit.requested = options.ellipsoids;
  fit.mesh_volume = mesh_volume(mesh);
  require_input(std::abs(fit.mesh_volume) > 0, what + ": the mesh encloses no volume");

  std::vector<Part> parts{make_part(std::move(triangles), options, what)};
  UnionVolume current = union_volume(ellipsoids_of(parts), options.volume_samples, options.seed);
  fit.factor_history.push_back(current.volume / std::abs(fit.mesh_volume));
  // Candidate cuts of each part, computed once per part (index-aligned with `parts`).
  std::vector<std::optional<std::vector<std::pair<Part, Part>>>> splits_of(1);

  while (static_cast<int>(parts.size()) < options.ellipsoids) {
    std::optional<std::tuple<std::size_t, std::size_t, UnionVolume>> best;  // part, cut, volume
    for (std::size_t p = 0; p < parts.size(); ++p) {
      if (!splits_of[p]) splits_of[p] = candidate_splits(parts[p], options, what);
      for (std::size_t c = 0; c < splits_of[p]->size(); ++c) {
        std::vector<Ellipsoid> candidate;
        for (std::size_t q = 0; q < parts.size(); ++q) {
          if (q != p) candidate.push_back(parts[q].fit.ellipsoid);
        }
        candidate.push_back((*splits_of[p])[c].first.fit.ellipsoid);
        candidate.push_back((*splits_of[p])[c].second.fit.ellipsoid);
        const UnionVolume volume = union_volume(candidate, options.volume_samples, options.seed);
        if (!best || volume.volume < std::get<2>(*best).volume) best = std::make_tuple(p, c, volume);
      }
    }
    // No cut makes the union smaller: more ellipsoids would give a worse factor, so stop here.
    if (!best || std::get<2>(*best).volume >= current.volume) break;
    const auto [p, c, volume] = *best;
    std::pair<Part, Part> chosen = std::move((*splits_of[p])[c]);
    parts.erase(parts.begin() + static_cast<std::ptrdiff_t>(p));
    splits_of.erase(splits_of.begin() + static_cast<std::ptrdiff_t>(p));
    parts.push_back(std::move(chosen.first));
    parts.push_back(std::move(chosen.second));
    splits_of.resize(parts.size());
    current = volume;
    fit.factor_history.push_back(current.volume / std::abs(fit.mesh_volume));
  }

  for (const Part& part : parts) fit.ellipsoids.push_back(part.fit);
  fit.union_volume = current.volume;
  fit.union_volume_exact = current.exact;
  fit.union_volume_standard_error = current.standard_error;
  fit.over_approximation = current.volume / std::abs(fit.mesh_volume);
  const std::vector<Ellipsoid> ellipsoids = ellipsoids_of(parts);
  fit.worst_vertex_excess = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      double level = std::numeric_limits<double>::infinity();
      for (const Ellipsoid& e : ellipsoids) level = std::min(level, e.level(mesh.vertices[t[corner]]));
      fit.worst_vertex_excess = std::max(fit.worst_vertex_excess, level);
    }
  }
  return fit;
}

}  // namespace ferry::geometry
