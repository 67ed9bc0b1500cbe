#pragma once
// Exact point–ellipsoid queries: closest and farthest points of a solid ellipsoid from a point, by the
// secular equation of the Lagrange conditions (docs/math.md §4.1). They are the building blocks of the
// region predicates of Defs. 1–3 (geometry/region_queries.h) and of the ellipsoid–ball distance.
#include <vector>

#include "geometry/ellipsoid.h"

namespace ferry::geometry {

/// Euclidean distance from p to the solid ellipsoid (in m); 0 when p is inside or on the surface.
/// Throws ferry::InputError if p is not finite.
double distance_to_point(const Ellipsoid& e, const Vec3& p);

/// The point of the solid closest to p (in m): p itself when p is inside, else on the surface.
Vec3 closest_point(const Ellipsoid& e, const Vec3& p);

/// Largest distance from p to a point of the solid ellipsoid (in m): max over x ∈ E of |x − p|.
double farthest_distance(const Ellipsoid& e, const Vec3& p);

/// A point of the surface at the farthest distance from p (in m). When several points tie (p on an
/// axis of symmetry), one of them.
Vec3 farthest_point(const Ellipsoid& e, const Vec3& p);

/// The same queries for a body that is a union of ellipsoids (Sec. 3). Throw ferry::InputError when
/// `body` is empty.
double distance_to_point(const std::vector<Ellipsoid>& body, const Vec3& p);
double farthest_distance(const std::vector<Ellipsoid>& body, const Vec3& p);

}  // namespace ferry::geometry
