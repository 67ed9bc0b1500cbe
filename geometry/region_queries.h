#pragma once
// Exact predicates and clearances between ellipsoids (or unions of them, the paper's rigid bodies) and
// balls (regions of interest and the workspace): Defs. 1–3 of the paper, docs/math.md §4.1, §4.3, §4.4.
#include <vector>

#include "geometry/ellipsoid.h"

namespace ferry::geometry {

/// Defs. 1–2: E lies in the ball with margin ε, i.e. every point of E is at most r − ε from the ball
/// centre (farthest distance ≤ r − ε). `margin` ε in m, finite and ≥ 0, else ferry::InputError.
/// Uses the cheap pre-tests |c_E − c_B| + a_max ≤ r − ε (inside) and |c_E − c_B| + a_min > r − ε (not
/// inside) before the exact farthest-point computation.
bool inside_ball(const Ellipsoid& e, const Ball& ball, double margin);

/// r − (farthest distance from the ball centre to E) (in m): the largest margin ε for which
/// inside_ball(e, ball, ε) holds; negative when E pokes out of the ball.
double containment_margin(const Ellipsoid& e, const Ball& ball);

/// E intersects the boundary sphere ∂B (Def. 3's condition on ∂π_m, docs/math.md §4.4):
/// dist(c_B, E) ≤ r ≤ farthest distance(c_B, E). A sphere inside the solid E counts as meeting it.
bool meets_sphere(const Ellipsoid& e, const Ball& ball);

/// Signed clearance between E and the sphere ∂B (in m): max(r − farthest(c_B, E), dist(c_B, E) − r).
/// Positive iff E does not meet ∂B, and then it is the Euclidean distance from E to ∂B (E inside the
/// open ball: r − farthest; E outside the closed ball: dist − r). Zero when E touches ∂B. Negative when
/// E meets ∂B, and then −(the smallest change of r that separates E from ∂B).
double sphere_clearance(const Ellipsoid& e, const Ball& ball);

/// Euclidean distance between the solid ellipsoid and the solid ball (in m), 0 when they overlap:
/// max(0, dist(c_B, E) − ρ) (docs/math.md §4.3, exact).
double distance_ellipsoid_ball(const Ellipsoid& e, const Ball& ball);

/// The same for a body made of a union of ellipsoids (Sec. 3): inside iff every ellipsoid is inside;
/// margin and clearance are the minima over the ellipsoids, distance the minimum; meets iff any meets.
/// Throw ferry::InputError when `body` is empty.
bool inside_ball(const std::vector<Ellipsoid>& body, const Ball& ball, double margin);
double containment_margin(const std::vector<Ellipsoid>& body, const Ball& ball);
bool meets_sphere(const std::vector<Ellipsoid>& body, const Ball& ball);
double sphere_clearance(const std::vector<Ellipsoid>& body, const Ball& ball);
double distance_ellipsoid_ball(const std::vector<Ellipsoid>& body, const Ball& ball);

}  // namespace ferry::geometry
