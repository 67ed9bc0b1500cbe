#include "geometry/pair_queries.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <utility>

#include "geometry/point_queries.h"
#include "geometry/region_queries.h"

namespace ferry::geometry {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// A strict total order on ellipsoids (centre, then semi-axes, then rotation, lexicographically), used
// to evaluate every pair in one canonical order so that (A,B) and (B,A) round identically.
bool canonically_before(const Ellipsoid& A, const Ellipsoid& B) {
  const auto key = [](const Ellipsoid& E) {
    std::array<double, 15> k{};
    for (int i = 0; i < 3; ++i) k[i] = E.center()[i];
    for (int i = 0; i < 3; ++i) k[3 + i] = E.semi_axes()[i];
    for (int i = 0; i < 9; ++i) k[6 + i] = E.rotation().data()[i];
    return k;
  };
  return key(A) < key(B);
}

// ---------------------------------------------------------------------------------------------
// Perram–Wertheim (docs/math.md §2.3b)

// f(λ) = λ(1−λ) rᵀG⁻¹r with G = (1−λ)P_A + λP_B, and its first two derivatives. With w = G⁻¹r,
// D = P_B − P_A and dw/dλ = −G⁻¹Dw:
//   f'  = (1−2λ) rᵀw − λ(1−λ) wᵀDw
//   f'' = −2 rᵀw − 2(1−2λ) wᵀDw + 2λ(1−λ) (Dw)ᵀG⁻¹(Dw)   (≤ 0: f is concave)
struct PwSample {
  double f, df, d2f;
  Vec3 w;
};

// G = L Lᵀ for a symmetric positive definite 3×3 G (its lower triangle is read), and solves with
// it. Written out because at this size Eigen::LLT spends most of its time outside the arithmetic
// (and on a norm for its condition estimate). The operations are Eigen's in Eigen's order (the
// factor column by column; each solve row by row, dotting a row of the factor with what is solved
// so far, as Eigen's unrolled fixed-size triangular solve does), so the results are the same to the
// bit (checked on 10⁶ random matrices).
class Cholesky3 {
 public:
  explicit Cholesky3(const Mat3& G) {
    l00_ = std::sqrt(G(0, 0));
    l10_ = G(1, 0) / l00_;
    l20_ = G(2, 0) / l00_;
    l11_ = std::sqrt(G(1, 1) - l10_ * l10_);
    l21_ = (G(2, 1) - l20_ * l10_) / l11_;
    l22_ = std::sqrt(G(2, 2) - (l20_ * l20_ + l21_ * l21_));
  }
  Vec3 solve(const Vec3& b) const {
    const double y0 = b[0] / l00_;
    const double y1 = (b[1] - y0 * l10_) / l11_;
    const double y2 = (b[2] - (l20_ * y0 + l21_ * y1)) / l22_;
    const double x2 = y2 / l22_;
    const double x1 = (y1 - l21_ * x2) / l11_;
    const double x0 = (y0 - (l10_ * x1 + l20_ * x2)) / l00_;
    return Vec3(x0, x1, x2);
  }

 private:
  double l00_, l10_, l20_, l11_, l21_, l22_;
};

// With D = P_B − P_A formed once per pair; `derivatives` false leaves df and d2f at 0 (the last
// sample, at the maximiser, needs only f and w).
PwSample sample_pw(const Mat3& P_A, const Mat3& P_B, const Mat3& D, const Vec3& r, double lambda, bool derivatives) {
  const Mat3 G = (1.0 - lambda) * P_A + lambda * P_B;
  const Cholesky3 G_factor(G);
  const Vec3 w = G_factor.solve(r);
  const double rw = r.dot(w);
  const double l1 = lambda * (1.0 - lambda);
  if (!derivatives) return {l1 * rw, 0.0, 0.0, w};
  const Vec3 Dw = D * w;
  const double wDw = w.dot(Dw);
  const double DwGDw = Dw.dot(G_factor.solve(Dw));
  return {l1 * rw, (1.0 - 2.0 * lambda) * rw - l1 * wDw,
          -2.0 * rw - 2.0 * (1.0 - 2.0 * lambda) * wDw + 2.0 * l1 * DwGDw, w};
}

PerramWertheim perram_wertheim_ordered(const Ellipsoid& A, const Ellipsoid& B) {
  PerramWertheim result;
  const Vec3 r = B.center() - A.center();
  if (r.isZero(0.0)) return result;  // concentric: f ≡ 0 on [0,1], every gradient vanishes
  const Mat3 P_A = A.shape_matrix();
  const Mat3 P_B = B.shape_matrix();
  const Mat3 D = P_B - P_A;

  // Start where the maximiser lies for two spheres, λ = ρ_A/(ρ_A+ρ_B), with ρ_X the radius of X
  // along r (ρ_X = |r| / √(rᵀP_X⁻¹r)).
  const double s_A = std::sqrt(r.dot(A.inverse_shape_matrix() * r));
  const double s_B = std::sqrt(r.dot(B.inverse_shape_matrix() * r));
  double lambda = s_B / (s_A + s_B);

  // f'(0) = rᵀP_A⁻¹r > 0 and f'(1) = −rᵀP_B⁻¹r < 0: keep a bracket [lo, hi] of the root of f' and
  // bisect whenever the Newton step leaves it (or rounding makes f'' non-negative).
  double lo = 0.0;
  double hi = 1.0;
  constexpr int kMaxIterations = 100;  // bisection alone needs ~53 to exhaust double precision
  // λ ∈ [0,1]: an absolute step of a few ulps of 1 is the resolution of λ itself.
  constexpr double kLambdaResolution = 4.0 * kEpsilon;
  for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
    result.iterations = iteration;
    const PwSample s = sample_pw(P_A, P_B, D, r, lambda, true);
    if (s.df == 0.0) break;
    (s.df > 0.0 ? lo : hi) = lambda;
    double next = s.d2f < 0.0 ? lambda - s.df / s.d2f : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - lambda);
    lambda = next;
    if (step <= kLambdaResolution || hi - lo <= kLambdaResolution) break;
  }

  const PwSample s = sample_pw(P_A, P_B, D, r, lambda, false);
  const double l1 = lambda * (1.0 - lambda);
  result.F = s.f;
  result.lambda = lambda;
  // Envelope theorem (docs/math.md §2.3b): ∂F/∂c_B = 2λ(1−λ) w, ∂F/∂ω_A = −2λ(1−λ)² (P_A w)×w,
  // ∂F/∂ω_B = −2λ²(1−λ) (P_B w)×w.
  result.dF_dcenter_B = 2.0 * l1 * s.w;
  result.dF_dcenter_A = -result.dF_dcenter_B;
  result.dF_drotation_A = -2.0 * l1 * (1.0 - lambda) * (P_A * s.w).cross(s.w);
  result.dF_drotation_B = -2.0 * l1 * lambda * (P_B * s.w).cross(s.w);
  return result;
}

// ---------------------------------------------------------------------------------------------
// Wang–Wang–Kim (docs/math.md §4.2)

enum class PencilVerdict { kSeparated, kNotSeparated, kIllConditioned };

// Roots of det(λ Q_A − Q_B), computed in the frame where A is the unit ball at the origin (a
// congruence, so the roots are unchanged): there Q_A = diag(1,1,1,−1) = Q_A⁻¹ and the roots are the
// eigenvalues of diag(1,1,1,−1)·Q_B.
Eigen::Matrix4d pencil_matrix(const Ellipsoid& A, const Ellipsoid& B) {
  // y = D_A⁻¹ R_Aᵀ (x − c_A) maps A onto the unit ball; B becomes {y : (y − c)ᵀ M (y − c) ≤ 1}.
  const Mat3 L_A = A.rotation() * A.semi_axes().asDiagonal();
  const Mat3 M = L_A.transpose() * B.inverse_shape_matrix() * L_A;
  const Vec3 c = A.semi_axes().cwiseInverse().asDiagonal() * (A.rotation().transpose() * (B.center() - A.center()));
  Eigen::Matrix4d pencil;
  pencil.topLeftCorner<3, 3>() = M;
  pencil.topRightCorner<3, 1>() = -M * c;
  pencil.bottomLeftCorner<1, 3>() = c.transpose() * M;  // row negated by Q_A⁻¹ = diag(1,1,1,−1)
  pencil(3, 3) = -(c.dot(M * c) - 1.0);
  return pencil;
}

Eigen::Vector4cd eigenvalues(const Eigen::Matrix4d& matrix) {
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(matrix, /*computeEigenvectors=*/false);
  // A failed QR iteration leaves NaN roots, which classify_pencil treats as ill-conditioned.
  if (solver.info() != Eigen::Success) return Eigen::Vector4cd::Constant(std::numeric_limits<double>::quiet_NaN());
  return solver.eigenvalues();
}

PencilVerdict classify_pencil(const Ellipsoid& A, const Ellipsoid& B) {
  // Swapping A and B maps each root λ to 1/λ and keeps the signs, so either order classifies the
  // pair; the one with the smaller matrix norm loses less to rounding (normalizing a large body to
  // the unit ball against a thin one inflates the other's quadric by (a_max/b_min)²).
  const Eigen::Matrix4d pencil_AB = pencil_matrix(A, B);
  const Eigen::Matrix4d pencil_BA = pencil_matrix(B, A);
  const Eigen::Matrix4d& pencil = pencil_BA.norm() < pencil_AB.norm() ? pencil_BA : pencil_AB;
  const Eigen::Vector4cd roots = eigenvalues(pencil);
  if (!roots.allFinite()) return PencilVerdict::kIllConditioned;

  std::array<std::complex<double>, 4> negative{};
  int negative_count = 0;
  for (int i = 0; i < 4; ++i) {
    if (roots[i].real() < 0.0) negative[static_cast<std::size_t>(negative_count++)] = roots[i];
  }
  if (negative_count == 0) return PencilVerdict::kNotSeparated;  // four positive roots: containment
  if (negative_count != 2) return PencilVerdict::kIllConditioned;  // impossible in exact arithmetic
  // Near contact the two negative roots merge into a double root and leave the real axis. Rounding
  // (ε‖N‖ on the matrix N) moves a double root λ by ~√(ε‖N‖|λ|), the perturbation of a 2×2 Jordan
  // block. Roots closer than 1000 times that are not trusted: the factor covers the eigenvector
  // conditioning; with 100, WWK still misclassified ~2% of pairs at gaps of 1e-14..1e-12 m where PW
  // was right on all of them; with 1000 none in 30 000 (docs/accuracy.md).
  const double separation = std::abs(negative[0] - negative[1]);
  const double mean_size = 0.5 * (std::abs(negative[0]) + std::abs(negative[1]));
  const double merge_distance = 1000.0 * std::sqrt(kEpsilon * pencil.norm() * mean_size);
  if (separation <= merge_distance) return PencilVerdict::kIllConditioned;
  // Real Schur form gives real roots an imaginary part of exactly zero; a conjugate pair has none.
  const bool both_real = negative[0].imag() == 0.0 && negative[1].imag() == 0.0;
  return both_real ? PencilVerdict::kSeparated : PencilVerdict::kNotSeparated;
}

SeparationResult separation_ordered(const Ellipsoid& A, const Ellipsoid& B) {
  switch (classify_pencil(A, B)) {
    case PencilVerdict::kSeparated:
      return {true, SeparationMethod::kWangWangKim};
    case PencilVerdict::kNotSeparated:
      return {false, SeparationMethod::kWangWangKim};
    case PencilVerdict::kIllConditioned:
      break;
  }
  return {perram_wertheim_ordered(A, B).F > 1.0, SeparationMethod::kPerramWertheimFallback};
}

// ---------------------------------------------------------------------------------------------
// Euclidean gap: Newton on the dual (docs/math.md §4.3 replaced by a certified method)

// The support function of the centred ellipsoid, h(n) = √(nᵀPn), and the support point P n / h(n).
struct Support {
  double h;
  Vec3 Pn;
};

Support support(const Mat3& P, const Vec3& n) {
  const Vec3 Pn = P * n;
  return {std::sqrt(n.dot(Pn)), Pn};
}

// Two unit vectors completing n to an orthonormal basis.
Eigen::Matrix<double, 3, 2> tangent_basis(const Vec3& n) {
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 t1 = n.cross(helper).normalized();
  Eigen::Matrix<double, 3, 2> T;
  T << t1, n.cross(t1);
  return T;
}

EllipsoidGap gap_ordered(const Ellipsoid& A, const Ellipsoid& B) {
  EllipsoidGap gap;
  if (!separation_ordered(A, B).separated) return gap;  // overlapping or touching: distance 0

  const Vec3 r = B.center() - A.center();
  const Mat3 P_A = A.shape_matrix();
  const Mat3 P_B = B.shape_matrix();
  // g(n) = nᵀr − h_A(n) − h_B(n) for unit n is the width of the slab between the supporting planes
  // of A (normal n) and B (normal −n): a lower bound on the distance, tight at the maximiser.
  const auto slab_width = [&](const Vec3& n) {
    return n.dot(r) - std::sqrt(n.dot(P_A * n)) - std::sqrt(n.dot(P_B * n));
  };
  // Rounding in g is a few ulps of the largest term; ask for the bounds to meet at 64 ulps of it.
  const double length_scale = r.norm() + A.max_semi_axis() + B.max_semi_axis();
  const double tolerance = 64.0 * kEpsilon * length_scale;
  const double rounding_noise = 8.0 * kEpsilon * length_scale;

  // Start from the Perram–Wertheim normal: the common normal of the two homothetically scaled
  // ellipsoids that just touch, exact when the bodies touch (separated implies r ≠ 0, so it exists).
  Vec3 n = perram_wertheim_ordered(A, B).dF_dcenter_B.normalized();

  gap.lower_bound = -std::numeric_limits<double>::infinity();
  gap.upper_bound = std::numeric_limits<double>::infinity();
  constexpr int kMaxIterations = 100;
  for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
    gap.iterations = iteration;
    const Support sA = support(P_A, n);
    const Support sB = support(P_B, n);
    const double g = n.dot(r) - sA.h - sB.h;
    const Vec3 x_A = A.center() + sA.Pn / sA.h;
    const Vec3 x_B = B.center() - sB.Pn / sB.h;
    const double primal = (x_B - x_A).norm();
    if (g > gap.lower_bound) {
      gap.lower_bound = g;
      gap.normal = n;
    }
    if (primal < gap.upper_bound) {
      gap.upper_bound = primal;
      gap.point_A = x_A;
      gap.point_B = x_B;
    }
    if (gap.upper_bound - gap.lower_bound <= tolerance) break;

    // Riemannian Newton step on the unit sphere. Euclidean gradient e = r − P_A n/h_A − P_B n/h_B,
    // Hessian H = −Σ (P/h − (Pn)(Pn)ᵀ/h³) ⪯ 0; on the sphere Hess = Tᵀ H T − (nᵀe) I with nᵀe = g
    // (g is 1-homogeneous). Using −|g| keeps it negative definite before g turns positive.
    const Vec3 e = r - sA.Pn / sA.h - sB.Pn / sB.h;
    const Mat3 H = -(P_A / sA.h - sA.Pn * sA.Pn.transpose() / (sA.h * sA.h * sA.h)) -
                   (P_B / sB.h - sB.Pn * sB.Pn.transpose() / (sB.h * sB.h * sB.h));
    const Eigen::Matrix<double, 3, 2> T = tangent_basis(n);
    const Eigen::Vector2d gradient = T.transpose() * e;
    const Eigen::Matrix2d hessian = T.transpose() * H * T - std::abs(g) * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d step = -hessian.ldlt().solve(gradient);
    // Backtracking (Armijo) on the slab width along the retraction n ← (n + T t·step)/|…|. Near the
    // maximum g is flat to second order and its increase drowns in rounding, so decreases within the
    // rounding noise of g are accepted: there the (quadratically convergent) gradient drives the step.
    const double slope = gradient.dot(step);
    double t = 1.0;
    Vec3 candidate = (n + T * step).normalized();
    while (t > 1e-12 && slab_width(candidate) < g + 1e-4 * t * slope - rounding_noise) {
      t *= 0.5;
      candidate = (n + t * (T * step)).normalized();
    }
    if (t * step.norm() <= kEpsilon) break;  // the step vanished below rounding: no further progress
    n = candidate;
  }
  gap.lower_bound = std::max(gap.lower_bound, 0.0);
  gap.distance = gap.upper_bound;
  return gap;
}

EllipsoidGap swapped(EllipsoidGap gap) {
  std::swap(gap.point_A, gap.point_B);
  gap.normal = -gap.normal;
  return gap;
}

}  // namespace

PerramWertheim perram_wertheim_contact(const Ellipsoid& A, const Ellipsoid& B) {
  if (!canonically_before(B, A)) return perram_wertheim_ordered(A, B);
  PerramWertheim result = perram_wertheim_ordered(B, A);
  result.lambda = 1.0 - result.lambda;
  std::swap(result.dF_dcenter_A, result.dF_dcenter_B);
  std::swap(result.dF_drotation_A, result.dF_drotation_B);
  return result;
}

double perram_wertheim(const Ellipsoid& A, const Ellipsoid& B) { return perram_wertheim_contact(A, B).F; }

Eigen::Vector4cd separation_pencil_roots(const Ellipsoid& A, const Ellipsoid& B) {
  return eigenvalues(pencil_matrix(A, B));
}

SeparationResult separation_test(const Ellipsoid& A, const Ellipsoid& B) {
  return canonically_before(B, A) ? separation_ordered(B, A) : separation_ordered(A, B);
}

bool separated(const Ellipsoid& A, const Ellipsoid& B) { return separation_test(A, B).separated; }

EllipsoidGap distance_with_witnesses(const Ellipsoid& A, const Ellipsoid& B) {
  return canonically_before(B, A) ? swapped(gap_ordered(B, A)) : gap_ordered(A, B);
}

double distance(const Ellipsoid& A, const Ellipsoid& B) { return distance_with_witnesses(A, B).distance; }

// Ellipsoid–ball: exact through the closest point of the ellipsoid to the ball centre (docs/math.md §4.3).
bool separated(const Ellipsoid& A, const Ball& B) { return distance_to_point(A, B.center) > B.radius; }
bool separated(const Ball& A, const Ellipsoid& B) { return separated(B, A); }
bool separated(const Ball& A, const Ball& B) { return (B.center - A.center).norm() > A.radius + B.radius; }

double distance(const Ellipsoid& A, const Ball& B) { return distance_ellipsoid_ball(A, B); }
double distance(const Ball& A, const Ellipsoid& B) { return distance_ellipsoid_ball(B, A); }
double distance(const Ball& A, const Ball& B) {
  return std::max(0.0, (B.center - A.center).norm() - A.radius - B.radius);
}

}  // namespace ferry::geometry
