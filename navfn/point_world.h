#pragma once
// The point-world substitute for the Tanner et al. (2003) transform that the paper's Sec. 4.1 relies
// on (that construction is not available: docs/math.md §2.2). Each pair of rigid bodies (ellipsoids, balls
// as spheres) is mapped to two points built from the Perram–Wertheim contact function F_AB
// (docs/math.md §2.3b): scale both bodies about their centres by 1/√F and take the points where the
// scaled surfaces touch. The points coincide exactly when the bodies touch, and their signed
// separation
//     s = |r| (1 − 1/√F),   r = c_B − c_A,
// is positive exactly when the bodies are disjoint, zero when they touch and negative when they
// overlap. For two spheres s is the exact Euclidean gap |r| − ρ_A − ρ_B.
#include "geometry/ellipsoid.h"

namespace ferry::navfn {

using geometry::Ellipsoid;
using geometry::Vec3;

/// The point-world images of a pair of bodies and the derivatives of their signed separation.
struct PointWorldPair {
  double F = 0.0;  ///< Perram–Wertheim contact function (dimensionless)
  /// The two points: h_A = c_A + (1−λ*) P_A G⁻¹ r / √F and h_B = c_B − λ* P_B G⁻¹ r / √F (in m), so that
  /// h_B − h_A = r (1 − 1/√F). Meaningless when the centres coincide (F = 0).
  Vec3 h_A = Vec3::Zero();
  Vec3 h_B = Vec3::Zero();
  /// s = |r|(1 − 1/√F) (in m): > 0 disjoint, 0 touching, < 0 overlapping; −∞ for coincident centres.
  double separation = 0.0;
  /// ∂s/∂c_A, ∂s/∂c_B (dimensionless) and ∂s/∂ω_A, ∂s/∂ω_B (in m/rad) for world-frame infinitesimal
  /// rotations of each body about its own centre. Zero when the centres coincide.
  Vec3 ds_dcenter_A = Vec3::Zero();
  Vec3 ds_dcenter_B = Vec3::Zero();
  Vec3 ds_drotation_A = Vec3::Zero();
  Vec3 ds_drotation_B = Vec3::Zero();
};

/// The point-world pair of two ellipsoids (spheres in closed form: λ* = ρ_A/(ρ_A+ρ_B), F = |r|²/(ρ_A+ρ_B)²,
/// no rotation dependence). Never throws.
PointWorldPair point_world_pair(const Ellipsoid& A, const Ellipsoid& B);
/// The same for two balls B(c_A, ρ_A), B(c_B, ρ_B) given by centre and radius (m), without building
/// Ellipsoid objects.
PointWorldPair point_world_spheres(const Vec3& c_A, double rho_A, const Vec3& c_B, double rho_B);
/// The same without the points h_A, h_B (zero, or the centres when they coincide): the separation and
/// its derivatives, all that (5) needs (the navigation function's per-step pair terms).
PointWorldPair point_world_spheres_separation(const Vec3& c_A, double rho_A, const Vec3& c_B, double rho_B);

/// The smooth saturation ψ that turns a normalized separation u = s / r_0 into an obstacle factor of
/// eq. (5): ψ(u) = 1 − (1 − u/u_c)³ for 0 ≤ u < u_c, 1 for u ≥ u_c, and the same cubic (negative) below 0.
/// ψ(0) = 0 with ψ'(0) = 3/u_c > 0 (a non-degenerate contact zero), and ψ is C² at u_c, where its first
/// two derivatives vanish, so a pair farther apart than the cutoff u_c has no influence at all (the
/// sensing-radius normalization of multi-agent NFs, docs/math.md §3, made twice differentiable).
struct Saturated {
  double value = 1.0;       ///< ψ(u)
  double derivative = 0.0;  ///< ψ'(u)
};
inline Saturated saturate(double u, double cutoff) {  // inline: it runs for every factor of every step
  if (u >= cutoff) return {1.0, 0.0};
  const double one_minus = 1.0 - u / cutoff;
  return {1.0 - one_minus * one_minus * one_minus, 3.0 * one_minus * one_minus / cutoff};
}

}  // namespace ferry::navfn
