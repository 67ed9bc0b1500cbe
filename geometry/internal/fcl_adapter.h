#pragma once
// The one entry point to FCL 0.7 for Ferry: the same pairwise queries as geometry/pair_queries.h,
// answered by FCL, as an independent reference (property tests, the verifier, benchmarks).
// The header exposes Ferry types only; FCL stays in fcl_adapter.cc.
//
// Shapes: fcl::Ellipsoidd for ellipsoids, fcl::Sphered for balls. Solver choices (measured on FCL
// 0.7.0, needle against disc of axis ratio 100, gaps 1e-6..1 m, see docs/accuracy.md):
// - collision uses GST_LIBCCD, because the shapes may overlap;
// - no signed distance is offered: GST_INDEP with signed distance aborts inside libfcl, and GST_LIBCCD
//   signed distance (EPA) also aborts on some overlapping ellipsoid pairs (assertion
//   isOutsidePolytopeFace in gjk_libccd-inl.h, seen within 200 random overlapping pairs);
// - unsigned distance uses GST_INDEP at tolerance 1e-12 m. GST_LIBCCD stalls at ~7e-6 m
//   overestimation for such shapes whatever the tolerance, GST_INDEP at 1e-9 at ~2e-6 m, at 1e-12 at
//   ~4e-9 m. Unsigned GST_INDEP on overlapping shapes is safe (it reports −1, mapped to 0 here).
#include "geometry/ellipsoid.h"

namespace ferry::geometry::internal {

inline constexpr double kFclCollisionTolerance = 1e-9;       ///< GJK tolerance of fcl::collide (in m)
inline constexpr double kFclDistanceTolerance = 1e-12;       ///< GST_INDEP unsigned distance (in m)

/// True iff FCL finds the solids disjoint (fcl::collide reports no contact).
bool fcl_separated(const Ellipsoid& A, const Ellipsoid& B);
bool fcl_separated(const Ellipsoid& A, const Ball& B);
bool fcl_separated(const Ball& A, const Ball& B);

/// FCL's Euclidean gap (in m); 0 when FCL finds them overlapping. Unsigned distance query (a few µs);
/// FCL overestimates the gap slightly (worst observed in docs/accuracy.md).
double fcl_distance(const Ellipsoid& A, const Ellipsoid& B);
double fcl_distance(const Ellipsoid& A, const Ball& B);
double fcl_distance(const Ball& A, const Ball& B);

}  // namespace ferry::geometry::internal
