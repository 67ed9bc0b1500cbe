#pragma once
// Seeded generators of ellipsoid pairs for the pair-query property and accuracy tests, with the exact
// answer built in: B is placed against a support point of A so that the gap is known by construction.
#include <algorithm>
#include <cmath>
#include <random>

#include "geometry/ellipsoid.h"
#include "geometry/random_rotation.h"
#include "random_ellipsoids.h"

namespace ferry::geometry::testing {

/// The shape families of the property tests.
enum class PairFamily {
  kGeneric,  ///< shapes of random_semi_axes (needles, discs, near-spheres, spheres, general)
  kNeedle,   ///< both bodies needles of axis ratio 100
  kFlat,     ///< both bodies flat discs of axis ratio 100
};

/// A pair with its true gap: distance(A, B) = gap when gap ≥ 0; overlapping when gap < 0.
struct ConstructedPair {
  Ellipsoid A;
  Ellipsoid B;
  double gap;  ///< in m; > 0 separated by exactly this, < 0 overlapping
};

inline Vec3 family_semi_axes(PairFamily family, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double scale = 0.05 * std::pow(40.0, unit(rng));  // 0.05 m to 2 m: robot parts to objects
  switch (family) {
    case PairFamily::kNeedle: return scale * Vec3(1.0, 0.01, 0.01);
    case PairFamily::kFlat: return scale * Vec3(1.0, 1.0, 0.01);
    case PairFamily::kGeneric: break;
  }
  return random_semi_axes(rng);
}

/// B placed so that its support point in direction −n lies at (support point of A in direction n) +
/// gap·n, for a uniformly random unit n. Both points have the common normal n, so for gap ≥ 0 they
/// are the closest points and the distance is exactly `gap` (up to rounding of the construction).
/// For gap < 0 the overlap is clamped to half the chord of A along −n, so that B's support point lies
/// strictly inside A: the pair certainly overlaps (the returned gap is the clamped value).
inline ConstructedPair pair_at_gap(PairFamily family, double gap, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coordinate(-2.0, 2.0);
  const Ellipsoid A(Vec3(coordinate(rng), coordinate(rng), coordinate(rng)), uniform_random_rotation(rng),
                    family_semi_axes(family, rng));
  const Mat3 R_B = uniform_random_rotation(rng);
  const Vec3 axes_B = family_semi_axes(family, rng);
  const Vec3 n = random_direction(rng);
  const Mat3 P_A = A.shape_matrix();
  const Mat3 P_B = R_B * axes_B.cwiseAbs2().asDiagonal() * R_B.transpose();
  const Vec3 x_A = A.center() + P_A * n / std::sqrt(n.dot(P_A * n));
  if (gap < 0.0) {
    // x_A − t n meets ∂A again at t = 2 (x_A − c)ᵀ M n / nᵀ M n with M = P_A⁻¹.
    const Mat3 M = A.inverse_shape_matrix();
    const double chord = 2.0 * (x_A - A.center()).dot(M * n) / n.dot(M * n);
    gap = std::max(gap, -0.5 * chord);
  }
  const Vec3 c_B = x_A + gap * n + P_B * n / std::sqrt(n.dot(P_B * n));
  return {A, Ellipsoid(c_B, R_B, axes_B), gap};
}

/// A ball of random radius whose surface is at exactly `gap` from A along A's normal n at a random
/// support point (the same construction as pair_at_gap, with a ball for B; no clamping, gap ≥ 0).
inline Ball ball_at_gap(const Ellipsoid& A, double gap, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double radius = 0.05 * std::pow(40.0, unit(rng));
  const Vec3 n = random_direction(rng);
  const Mat3 P_A = A.shape_matrix();
  const Vec3 x_A = A.center() + P_A * n / std::sqrt(n.dot(P_A * n));
  return Ball(x_A + (gap + radius) * n, radius);
}

/// A gap log-uniform in [1e-6, 1] m with a random sign: the near-contact regime.
inline double random_signed_gap(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> exponent(-6.0, 0.0);
  const double magnitude = std::pow(10.0, exponent(rng));
  return std::bernoulli_distribution(0.5)(rng) ? magnitude : -magnitude;
}

/// Length scale of a pair, to turn rounding budgets (in ulps) into absolute tolerances (in m).
inline double pair_scale(const Ellipsoid& A, const Ellipsoid& B) {
  return A.center().norm() + B.center().norm() + A.max_semi_axis() + B.max_semi_axis();
}

/// Two shapes in general position: independent random poses in a 4 m cube, mostly separated, some
/// overlapping.
inline ConstructedPair generic_pair(std::mt19937_64& rng) {
  return {random_ellipsoid(rng, 2.0), random_ellipsoid(rng, 2.0), std::nan("")};
}

}  // namespace ferry::geometry::testing
