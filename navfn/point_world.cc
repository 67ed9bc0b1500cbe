#include "navfn/point_world.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "geometry/pair_queries.h"

namespace ferry::navfn {

PointWorldPair point_world_pair(const Ellipsoid& A, const Ellipsoid& B) {
  PointWorldPair pair;
  const Vec3 r = B.center() - A.center();
  const double distance = r.norm();
  if (distance == 0.0) {
    pair.separation = -std::numeric_limits<double>::infinity();
    pair.h_A = A.center();
    pair.h_B = B.center();
    return pair;
  }
  const Vec3 r_hat = r / distance;

  double lambda = 0.0;
  Vec3 dF_dcB, dF_dwA = Vec3::Zero(), dF_dwB = Vec3::Zero();
  if (A.is_sphere() && B.is_sphere()) {
    // Closed form (math.md §2.3c): G = ((1−λ)ρ_A² + λρ_B²) I is maximised at λ* = ρ_A/(ρ_A+ρ_B).
    const double rho_A = A.max_semi_axis();
    const double rho_B = B.max_semi_axis();
    const double rho = rho_A + rho_B;
    lambda = rho_A / rho;
    pair.F = (distance * distance) / (rho * rho);
    dF_dcB = 2.0 * r / (rho * rho);
  } else {
    const geometry::PerramWertheim pw = geometry::perram_wertheim_contact(A, B);
    lambda = pw.lambda;
    pair.F = pw.F;
    dF_dcB = pw.dF_dcenter_B;
    dF_dwA = pw.dF_drotation_A;
    dF_dwB = pw.dF_drotation_B;
  }

  const double sqrt_F = std::sqrt(pair.F);
  pair.separation = distance * (1.0 - 1.0 / sqrt_F);
  // The touching points of the bodies scaled by √F are c_A + (1−λ)P_A w = c_B − λ P_B w, w = G⁻¹r
  // (their difference is G w = r); scaling back by 1/√F about each centre gives h_A and h_B.
  const geometry::Mat3 G = (1.0 - lambda) * A.shape_matrix() + lambda * B.shape_matrix();
  const Vec3 w = G.llt().solve(r);
  pair.h_A = A.center() + (1.0 - lambda) * (A.shape_matrix() * w) / sqrt_F;
  pair.h_B = B.center() - lambda * (B.shape_matrix() * w) / sqrt_F;

  // s = |r| − |r| F^{-1/2}: ∂s = (1 − F^{-1/2}) ∂|r| + |r| F^{-3/2}/2 ∂F.
  const double dF_weight = 0.5 * distance / (pair.F * sqrt_F);
  pair.ds_dcenter_B = (1.0 - 1.0 / sqrt_F) * r_hat + dF_weight * dF_dcB;
  pair.ds_dcenter_A = -pair.ds_dcenter_B;
  pair.ds_drotation_A = dF_weight * dF_dwA;
  pair.ds_drotation_B = dF_weight * dF_dwB;
  return pair;
}

Saturated saturate(double u, double cutoff) {
  if (u >= cutoff) return {1.0, 0.0};
  const double one_minus = 1.0 - u / cutoff;
  return {1.0 - one_minus * one_minus * one_minus, 3.0 * one_minus * one_minus / cutoff};
}

}  // namespace ferry::navfn
