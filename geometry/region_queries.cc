#include "geometry/region_queries.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"
#include "geometry/internal/body_checks.h"
#include "geometry/point_queries.h"

namespace ferry::geometry {
using internal::require_nonempty;

namespace {

// The message is built only on failure: inside_ball runs at every sample of every round.
void require_margin(double margin) {
  if (std::isfinite(margin) && margin >= 0) return;
  throw InputError("inside_ball: margin must be finite and >= 0 (got " + full_precision(margin) + ")");
}

double centre_distance(const Ellipsoid& e, const Ball& ball) { return (e.center() - ball.center).norm(); }

}  // namespace

bool inside_ball(const Ellipsoid& e, const Ball& ball, double margin) {
  require_margin(margin);
  const double allowed = ball.radius - margin;
  const double offset = centre_distance(e, ball);
  // E ⊂ B(c_E, a_max) gives the sufficient test; B(c_E, a_min) ⊂ E the necessary one (docs/math.md §4.1).
  if (offset + e.max_semi_axis() <= allowed) return true;
  if (offset + e.min_semi_axis() > allowed) return false;
  return farthest_distance(e, ball.center) <= allowed;
}

double containment_margin(const Ellipsoid& e, const Ball& ball) {
  return ball.radius - farthest_distance(e, ball.center);
}

bool meets_sphere(const Ellipsoid& e, const Ball& ball) {
  const double offset = centre_distance(e, ball);
  // E ⊂ B(c_E, a_max): entirely outside the ball, or entirely inside its interior, misses the sphere.
  if (offset - e.max_semi_axis() > ball.radius) return false;
  if (offset + e.max_semi_axis() < ball.radius) return false;
  return sphere_clearance(e, ball) <= 0.0;
}

double sphere_clearance(const Ellipsoid& e, const Ball& ball) {
  // §4.4: E misses ∂B iff it lies in the open ball (farthest < r) or outside the closed one (dist > r).
  return std::max(ball.radius - farthest_distance(e, ball.center), distance_to_point(e, ball.center) - ball.radius);
}

double distance_ellipsoid_ball(const Ellipsoid& e, const Ball& ball) {
  return std::max(0.0, distance_to_point(e, ball.center) - ball.radius);
}

bool inside_ball(const std::vector<Ellipsoid>& body, const Ball& ball, double margin) {
  require_nonempty(body, "inside_ball");
  return std::all_of(body.begin(), body.end(), [&](const Ellipsoid& e) { return inside_ball(e, ball, margin); });
}

double containment_margin(const std::vector<Ellipsoid>& body, const Ball& ball) {
  require_nonempty(body, "containment_margin");
  double margin = std::numeric_limits<double>::infinity();
  for (const Ellipsoid& e : body) margin = std::min(margin, containment_margin(e, ball));
  return margin;
}

bool meets_sphere(const std::vector<Ellipsoid>& body, const Ball& ball) {
  require_nonempty(body, "meets_sphere");
  return std::any_of(body.begin(), body.end(), [&](const Ellipsoid& e) { return meets_sphere(e, ball); });
}

double sphere_clearance(const std::vector<Ellipsoid>& body, const Ball& ball) {
  require_nonempty(body, "sphere_clearance");
  double clearance = std::numeric_limits<double>::infinity();
  for (const Ellipsoid& e : body) clearance = std::min(clearance, sphere_clearance(e, ball));
  return clearance;
}

double distance_ellipsoid_ball(const std::vector<Ellipsoid>& body, const Ball& ball) {
  require_nonempty(body, "distance_ellipsoid_ball");
  double distance = std::numeric_limits<double>::infinity();
  for (const Ellipsoid& e : body) distance = std::min(distance, distance_ellipsoid_ball(e, ball));
  return distance;
}

}  // namespace ferry::geometry
