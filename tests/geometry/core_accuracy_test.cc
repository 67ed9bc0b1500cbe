// Characterization test of the accuracy contract in docs/accuracy.md ("Point, region and fit queries"):
// recomputes every `point.*`, `region.*` and `fit.*` row on the same seeded samples and fails when an
// error grows past the table (a regression) or shrinks below a tenth of it (the table is stale: tighten
// it). Rows documented as 0 must measure exactly 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "common/errors.h"
#include "geometry/fit.h"
#include "geometry/point_queries.h"
#include "geometry/random_rotation.h"
#include "geometry/region_queries.h"
#include "accuracy_table.h"
#include "random_ellipsoids.h"

namespace ferry::geometry {
namespace {

using Real = long double;  // the reference's precision: 64-bit mantissa against the tested 53-bit
using RealVec = Eigen::Matrix<Real, 3, 1>;


// Local coordinates u = Rᵀ(p − c) in extended precision.
RealVec local_point(const Ellipsoid& e, const Vec3& p) {
  const Eigen::Matrix<Real, 3, 3> R = e.rotation().cast<Real>();
  return R.transpose() * (p.cast<Real>() - e.center().cast<Real>());
}

// Root of the decreasing function F(x) = Σ w_i²/(o_i + x)² − 1 on [lower, upper] by plain bisection.
Real bisect(const RealVec& w, const RealVec& o, Real lower, Real upper) {
  const auto F = [&](Real x) {
    Real value = -1;
    for (int i = 0; i < 3; ++i) {
      if (w[i] != 0) value += (w[i] / (o[i] + x)) * (w[i] / (o[i] + x));
    }
    return value;
  };
  for (int iteration = 0; iteration < 400 && upper - lower > 0; ++iteration) {
    const Real middle = (lower + upper) / 2;
    if (middle == lower || middle == upper) break;
    (F(middle) > 0 ? lower : upper) = middle;
  }
  return (lower + upper) / 2;
}

// Reference closest distance (docs/math.md §4.1), extended precision.
Real reference_distance(const Ellipsoid& e, const Vec3& p) {
  const RealVec u = local_point(e, p);
  const RealVec a = e.semi_axes().cast<Real>();
  if (u.cwiseQuotient(a).squaredNorm() <= 1) return 0;
  const RealVec a2 = a.cwiseAbs2();
  const Real t = bisect(a.cwiseProduct(u), a2, 0, a.maxCoeff() * u.norm());
  RealVec offset;
  for (int i = 0; i < 3; ++i) offset[i] = t * u[i] / (a2[i] + t);
  return offset.norm();
}

// Reference farthest distance, extended precision, multiplier t = −a_max² − s as in the library.
Real reference_farthest(const Ellipsoid& e, const Vec3& p) {
  const RealVec u = local_point(e, p);
  const RealVec a = e.semi_axes().cast<Real>();
  const Real a_max = a.maxCoeff();
  RealVec gap;
  Real major2 = 0;
  for (int i = 0; i < 3; ++i) {
    gap[i] = (a_max - a[i]) * (a_max + a[i]);
    if (gap[i] == 0) major2 += u[i] * u[i];
  }
  const RealVec w = a.cwiseProduct(u);
  if (major2 == 0) {
    Real pole_value = -1, distance2 = 0;
    for (int i = 0; i < 3; ++i) {
      if (gap[i] == 0) continue;
      pole_value += (w[i] / gap[i]) * (w[i] / gap[i]);
      distance2 += (a_max * a_max * u[i] / gap[i]) * (a_max * a_max * u[i] / gap[i]);
    }
    if (pole_value <= 0) return std::sqrt(distance2 - a_max * a_max * pole_value);
  }
  const Real s = bisect(w, gap, 0, a_max * u.norm());
  RealVec offset;
  for (int i = 0; i < 3; ++i) offset[i] = (a_max * a_max + s) * u[i] / (gap[i] + s);
  return offset.norm();
}

std::map<std::string, double> measured_rows() {
  std::map<std::string, double> rows;
  constexpr int kSamples = 10000;
  {
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double distance = 0, farthest = 0, clearance = 0;
    for (int k = 0; k < kSamples; ++k) {
      const double r = 0.01 + 3.0 * unit(rng);
      const Ellipsoid sphere(Vec3(unit(rng), unit(rng), unit(rng)), uniform_random_rotation(rng), Vec3::Constant(r));
      const Vec3 p = sphere.center() + 4.0 * r * unit(rng) * testing::random_direction(rng);
      const double offset = (p - sphere.center()).norm();
      const double scale = testing::query_scale(sphere, p);
      distance = std::max(distance, std::abs(distance_to_point(sphere, p) - std::max(0.0, offset - r)) / scale);
      farthest = std::max(farthest, std::abs(farthest_distance(sphere, p) - (offset + r)) / scale);
      const Ball ball(p, 0.05 + 2.0 * unit(rng));
      const double exact = std::max(ball.radius - offset - r, std::max(0.0, offset - r) - ball.radius);
      clearance = std::max(clearance, std::abs(sphere_clearance(sphere, ball) - exact) / (scale + ball.radius));
    }
    rows["point.distance.sphere"] = distance;
    rows["point.farthest.sphere"] = farthest;
    rows["region.clearance.sphere"] = clearance;
  }
  {
    std::mt19937_64 rng(32);
    double distance = 0, farthest = 0;
    for (int k = 0; k < kSamples; ++k) {
      const Ellipsoid e = testing::random_ellipsoid(rng);
      const Vec3 p = testing::random_query_point(e, rng);
      const double scale = testing::query_scale(e, p);
      distance = std::max(distance, static_cast<double>(std::abs(distance_to_point(e, p) - reference_distance(e, p))) / scale);
      farthest = std::max(farthest, static_cast<double>(std::abs(farthest_distance(e, p) - reference_farthest(e, p))) / scale);
    }
    rows["point.distance.general"] = distance;
    rows["point.farthest.general"] = farthest;
  }
  {
    std::mt19937_64 rng(33);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double axes_error = 0;
    for (int k = 0; k < 1000; ++k) {
      const Vec3 half(0.01 + unit(rng), 0.01 + unit(rng), 0.01 + unit(rng));
      const Pose X = uniform_random_pose(rng, 3.0);
      std::vector<Vec3> corners;
      for (int i = 0; i < 8; ++i) {
        corners.push_back(X * Vec3((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 1 : -1) * half.z()));
      }
      const Ellipsoid mvee = minimum_volume_enclosing_ellipsoid(corners, "box").ellipsoid;
      std::vector<double> got{mvee.semi_axes().x(), mvee.semi_axes().y(), mvee.semi_axes().z()};
      std::vector<double> want{std::sqrt(3.0) * half.x(), std::sqrt(3.0) * half.y(), std::sqrt(3.0) * half.z()};
      std::sort(got.begin(), got.end());
      std::sort(want.begin(), want.end());
      for (int i = 0; i < 3; ++i) axes_error = std::max(axes_error, std::abs(got[i] - want[i]) / want[2]);
    }
    rows["fit.box.semi_axes"] = axes_error;
  }
  {
    std::mt19937_64 rng(34);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double excess = 0;
    for (int k = 0; k < 200; ++k) {
      const Ellipsoid e = testing::random_ellipsoid(rng);
      std::vector<Vec3> points = testing::random_surface_points(e, 200, rng);
      for (int i = 0; i < 50; ++i) points.push_back(e.center() + 3.0 * e.max_semi_axis() * unit(rng) * testing::random_direction(rng));
      const Ellipsoid mvee = minimum_volume_enclosing_ellipsoid(points, "cloud").ellipsoid;
      for (const Vec3& p : points) excess = std::max(excess, mvee.level(p));
    }
    rows["fit.enclosure.excess"] = excess;
  }
  {
    const double exact = 8.0 * M_PI / 3.0 - 5.0 * M_PI / 12.0;  // two unit spheres, centres 1 m apart
    const UnionVolume estimate =
        union_volume({Ellipsoid::sphere(Vec3::Zero(), 1.0), Ellipsoid::sphere(Vec3(1, 0, 0), 1.0)}, 20000, 1);
    rows["fit.union_volume.lens"] = std::abs(estimate.volume - exact) / exact;
  }
  return rows;
}

TEST(CoreAccuracy, MatchesTheDocumentedTable) {
  testing::expect_matches_accuracy_table(testing::documented_accuracy_rows({"point.", "region.", "fit."}), measured_rows());
}

}  // namespace
}  // namespace ferry::geometry
