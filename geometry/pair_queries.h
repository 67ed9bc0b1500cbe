#pragma once
// Pairwise queries between solid ellipsoids and balls: the Perram–Wertheim contact function with its
// analytic gradients (the pair term of the navigation function, eq. (5) of the paper, docs/math.md §2.3b),
// the exact Wang–Wang–Kim separation test (docs/math.md §4.2) and the Euclidean gap (docs/math.md §4.3).
//
// Every query is symmetric in (A, B) bit for bit: the pair is put in a canonical order before any
// arithmetic, so that swapping the arguments cannot change a rounding.
#include <Eigen/Core>

#include "geometry/ellipsoid.h"

namespace ferry::geometry {

/// The Perram–Wertheim contact function of two ellipsoids and its derivatives.
/// F = max_{λ∈[0,1]} λ(1−λ) rᵀ G(λ)⁻¹ r with r = c_B − c_A and G(λ) = (1−λ) P_A + λ P_B.
/// √F is the factor by which both ellipsoids, scaled about their centres, would just touch, so
/// separated ⇔ F > 1, touching ⇔ F = 1, overlapping ⇔ F < 1.
struct PerramWertheim {
  double F = 0.0;       ///< contact function (dimensionless)
  double lambda = 0.5;  ///< the maximiser λ* ∈ (0, 1); 0.5 when the centres coincide (then F ≡ 0)
  /// ∂F/∂c_A and ∂F/∂c_B (in 1/m); ∂F/∂c_A = −∂F/∂c_B.
  Vec3 dF_dcenter_A = Vec3::Zero();
  Vec3 dF_dcenter_B = Vec3::Zero();
  /// ∂F/∂ω for a world-frame infinitesimal rotation ω of A (resp. B) about its own centre,
  /// R ← exp([ω]×) R (in 1/rad).
  Vec3 dF_drotation_A = Vec3::Zero();
  Vec3 dF_drotation_B = Vec3::Zero();
  int iterations = 0;  ///< safeguarded Newton iterations used
};

/// F_AB with λ* and the envelope-theorem gradients of docs/math.md §2.3b. Never throws; accurate for axis
/// ratios up to at least 1e3 (λ* is bracketed, so Newton cannot leave [0, 1]).
PerramWertheim perram_wertheim_contact(const Ellipsoid& A, const Ellipsoid& B);
/// F_AB alone (dimensionless).
double perram_wertheim(const Ellipsoid& A, const Ellipsoid& B);

/// True iff the solids are disjoint. Wang–Wang–Kim: the pencil det(λ Q_A − Q_B) of the homogeneous
/// quadrics (negative inside) has two distinct negative real roots iff the ellipsoids are separated.
/// Where that classification is ill-conditioned (the negative roots nearly merged, near contact),
/// the answer comes from the Perram–Wertheim function instead (F > 1), which is well conditioned there.
bool separated(const Ellipsoid& A, const Ellipsoid& B);
bool separated(const Ellipsoid& A, const Ball& B);
bool separated(const Ball& A, const Ellipsoid& B);
bool separated(const Ball& A, const Ball& B);

/// The four roots of det(λ Q_A − Q_B), Q the homogeneous quadric normalized to be −1 at the centre
/// (docs/math.md §4.2): always two positive roots; two distinct negative real roots iff separated, a
/// negative double root when touching, a complex pair when overlapping, four positive roots when one
/// contains the other. Swapping A and B maps every root λ to 1/λ.
Eigen::Vector4cd separation_pencil_roots(const Ellipsoid& A, const Ellipsoid& B);

/// How `separated` reached its answer (for tests and diagnostics).
enum class SeparationMethod { kWangWangKim, kPerramWertheimFallback };
struct SeparationResult {
  bool separated = false;
  SeparationMethod method = SeparationMethod::kWangWangKim;
};
SeparationResult separation_test(const Ellipsoid& A, const Ellipsoid& B);

/// Euclidean gap between two solid ellipsoids with witness points and a certificate.
struct EllipsoidGap {
  double distance = 0.0;     ///< min |x − y| over x ∈ A, y ∈ B; 0 if they overlap (in m)
  double lower_bound = 0.0;  ///< certified: distance ≥ lower_bound (separating planes, in m)
  double upper_bound = 0.0;  ///< certified: distance ≤ upper_bound (|x_A − x_B|, in m)
  Vec3 point_A = Vec3::Zero();  ///< closest point on A (in m); meaningless when overlapping
  Vec3 point_B = Vec3::Zero();  ///< closest point on B (in m); meaningless when overlapping
  Vec3 normal = Vec3::Zero();   ///< unit direction from A to B of the separating planes
  int iterations = 0;
};

/// The gap by Newton's method on the dual problem
///   distance = max_{|n|=1} nᵀ(c_B − c_A) − √(nᵀ P_A n) − √(nᵀ P_B n),
/// (the widest slab between supporting planes), stopped by the duality gap between the primal value
/// |x_A(n) − x_B(n)| of the two support points and the dual value. Overlap (decided by `separated`)
/// gives distance 0.
EllipsoidGap distance_with_witnesses(const Ellipsoid& A, const Ellipsoid& B);

/// Euclidean gap between the solids (in m), 0 if they overlap.
double distance(const Ellipsoid& A, const Ellipsoid& B);
double distance(const Ellipsoid& A, const Ball& B);
double distance(const Ball& A, const Ellipsoid& B);
double distance(const Ball& A, const Ball& B);

}  // namespace ferry::geometry
