#include "geometry/point_queries.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/errors.h"
#include "geometry/internal/body_checks.h"

namespace ferry::geometry {
using internal::require_nonempty;

namespace {

// Both queries reduce to one scalar equation in the Lagrange multiplier x of the stationarity
// condition (docs/math.md §4.1), written in local coordinates u = Rᵀ(p − c):
//   F(x) = Σ_i w_i² / (o_i + x)² − 1,  w_i = a_i u_i,
// with offsets o_i chosen so that every o_i + x > 0 on the search interval. There each term is
// decreasing and convex, so F is too and has one root. Newton's method started left of the root (where
// F ≥ 0) then climbs monotonically towards it (the tangent of a convex function stays below it); the
// bracket catches the rounding noise near the root, where a step may leave it, by bisecting instead.
struct SecularEquation {
  Vec3 weight;  // w_i = a_i u_i (in m²)
  Vec3 offset;  // o_i (in m²)

  // F(x) and F'(x). Terms with w_i = 0 are skipped: their o_i + x may be 0 (degenerate farthest point).
  void evaluate(double x, double& value, double& slope) const {
    value = -1.0;
    slope = 0.0;
    for (int i = 0; i < 3; ++i) {
      if (weight[i] == 0.0) continue;
      const double ratio = weight[i] / (offset[i] + x);
      value += ratio * ratio;
      slope -= 2.0 * ratio * ratio / (offset[i] + x);
    }
  }

  // The root in [lower, upper], given F(lower) ≥ 0 ≥ F(upper) mathematically; `start` in between
  // with F(start) ≥ 0 is where Newton begins.
  double root(double lower, double upper, double start) const {
    constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
    constexpr double kTiny = std::numeric_limits<double>::min();
    // Bisection alone needs < 1100 halvings to go from DBL_MAX to DBL_MIN; Newton needs a few dozen.
    constexpr int kMaxIterations = 1200;
    double x = std::clamp(start, lower, upper);
    for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
      double value = 0, slope = 0;
      evaluate(x, value, slope);
      if (value == 0.0) return x;
      if (value > 0.0) {
        lower = x;
      } else {
        upper = x;
      }
      double next = x - value / slope;
      if (!(next > lower && next < upper)) next = 0.5 * (lower + upper);
      if (std::abs(next - x) <= 2.0 * kEpsilon * std::max(std::abs(x), kTiny)) return next;
      x = next;
    }
    return x;
  }
};

void require_finite_point(const Vec3& p, const char* query) {
  if (p.allFinite()) return;
  std::ostringstream text;
  text.precision(17);
  text << query << ": the query point must be finite (got [" << p.x() << ", " << p.y() << ", " << p.z() << "])";
  throw InputError(text.str());
}

// Closest point of the surface in local coordinates, for u outside the solid: the root t* > 0 of F with
// o_i = a_i², y_i = a_i² u_i / (a_i² + t*).
Vec3 local_closest_surface_point(const Vec3& u, const Vec3& a) {
  const Vec3 a2 = a.cwiseAbs2();
  const SecularEquation equation{a.cwiseProduct(u), a2};
  // Lower bounds of t*: F(t) ≥ (a_i u_i / (a_i² + t))² − 1, and F(t) ≥ a_min² |u|² / (a_max² + t)² − 1.
  double start = std::max(0.0, a.minCoeff() * u.norm() - a2.maxCoeff());
  for (int i = 0; i < 3; ++i) start = std::max(start, a[i] * std::abs(u[i]) - a2[i]);
  // Upper bound: a_i² / (a_i² + t)² < a_max² / t², so F(a_max |u|) ≤ 0.
  const double t = equation.root(0.0, a.maxCoeff() * u.norm(), start);
  return a2.cwiseProduct(u).cwiseQuotient((a2.array() + t).matrix());
}

struct LocalFarthest {
  Vec3 y;           // farthest surface point, local coordinates (in m)
  double distance;  // |y − u| (in m)
};

// Farthest point in local coordinates. The multiplier is t = −a_max² − s with s ≥ 0; writing the
// denominators as gap_i + s, gap_i = a_max² − a_i² (exactly 0 on the major axes), keeps them accurate
// when the root is close to the pole −a_max².
LocalFarthest local_farthest(const Vec3& u, const Vec3& a) {
  const double a_max = a.maxCoeff();
  const double a_max2 = a_max * a_max;
  Vec3 gap;
  double major_norm2 = 0;  // |u| restricted to the major axes, squared
  for (int i = 0; i < 3; ++i) {
    gap[i] = (a_max - a[i]) * (a_max + a[i]);
    if (gap[i] == 0.0) major_norm2 += u[i] * u[i];
  }
  const SecularEquation equation{a.cwiseProduct(u), gap};

  if (major_norm2 == 0.0) {
    // Degenerate case (e.g. p at the centre): F is finite at s = 0. If F(0) ≤ 0, the farthest points sit
    // at the pole s = 0, the minor components fixed and the major ones taking the rest of the surface
    // constraint (docs/math.md §4.1). If F(0) > 0 there is a root s* > 0 as in the regular case.
    double value_at_pole = 0, slope = 0;
    equation.evaluate(0.0, value_at_pole, slope);
    if (value_at_pole <= 0.0) {
      LocalFarthest result{Vec3::Zero(), 0.0};
      double distance2 = 0;
      int first_major = -1;
      for (int i = 0; i < 3; ++i) {
        if (gap[i] == 0.0) {
          if (first_major < 0) first_major = i;
          continue;
        }
        result.y[i] = -a[i] * a[i] * u[i] / gap[i];
        const double offset = a_max2 * u[i] / gap[i];
        distance2 += offset * offset;
      }
      result.y[first_major] = a_max * std::sqrt(-value_at_pole);
      result.distance = std::sqrt(distance2 + a_max2 * -value_at_pole);
      return result;
    }
  }
  // F(s) ≥ a_max² |u_major|² / s² − 1, so F ≥ 0 at s = a_max |u_major|; and gap_i + s ≥ s with a_i ≤ a_max
  // gives F(a_max |u|) ≤ 0.
  const double s = equation.root(0.0, a_max * u.norm(), a_max * std::sqrt(major_norm2));
  const Vec3 denominator = (gap.array() + s).matrix();
  LocalFarthest result;
  result.y = -a.cwiseAbs2().cwiseProduct(u).cwiseQuotient(denominator);
  result.distance = ((a_max2 + s) * u.cwiseQuotient(denominator)).norm();
  return result;
}

Vec3 local_coordinates(const Ellipsoid& e, const Vec3& p) { return e.rotation().transpose() * (p - e.center()); }

bool local_inside(const Vec3& u, const Vec3& a) { return u.cwiseQuotient(a).squaredNorm() <= 1.0; }

}  // namespace

double distance_to_point(const Ellipsoid& e, const Vec3& p) {
  require_finite_point(p, "distance_to_point");
  const Vec3 u = local_coordinates(e, p);
  const Vec3& a = e.semi_axes();
  if (local_inside(u, a)) return 0.0;
  return (u - local_closest_surface_point(u, a)).norm();
}

Vec3 closest_point(const Ellipsoid& e, const Vec3& p) {
  require_finite_point(p, "closest_point");
  const Vec3 u = local_coordinates(e, p);
  const Vec3& a = e.semi_axes();
  if (local_inside(u, a)) return p;
  return e.center() + e.rotation() * local_closest_surface_point(u, a);
}

double farthest_distance(const Ellipsoid& e, const Vec3& p) {
  require_finite_point(p, "farthest_distance");
  return local_farthest(local_coordinates(e, p), e.semi_axes()).distance;
}

Vec3 farthest_point(const Ellipsoid& e, const Vec3& p) {
  require_finite_point(p, "farthest_point");
  return e.center() + e.rotation() * local_farthest(local_coordinates(e, p), e.semi_axes()).y;
}

double distance_to_point(const std::vector<Ellipsoid>& body, const Vec3& p) {
  require_nonempty(body, "distance_to_point");
  double distance = std::numeric_limits<double>::infinity();
  for (const Ellipsoid& e : body) distance = std::min(distance, distance_to_point(e, p));
  return distance;
}

double farthest_distance(const std::vector<Ellipsoid>& body, const Vec3& p) {
  require_nonempty(body, "farthest_distance");
  double distance = 0;
  for (const Ellipsoid& e : body) distance = std::max(distance, farthest_distance(e, p));
  return distance;
}

}  // namespace ferry::geometry
