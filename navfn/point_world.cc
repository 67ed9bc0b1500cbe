#include "navfn/point_world.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "geometry/pair_queries.h"

namespace ferry::navfn {

namespace {

// s = |r|(1 − 1/√F) and its derivatives from F and the derivatives of F (docs/math.md §2.3b).
PointWorldPair from_contact_function(const Vec3& c_A, const Vec3& c_B, double F, const Vec3& dF_dcB,
                                     const Vec3& dF_dwA, const Vec3& dF_dwB) {
  PointWorldPair pair;
  const Vec3 r = c_B - c_A;
  const double distance = r.norm();
  pair.F = F;
  const double sqrt_F = std::sqrt(F);
  pair.separation = distance * (1.0 - 1.0 / sqrt_F);
  // ∂s = (1 − F^{-1/2}) ∂|r| + |r| F^{-3/2}/2 ∂F.
  const double dF_weight = 0.5 * distance / (F * sqrt_F);
  pair.ds_dcenter_B = (1.0 - 1.0 / sqrt_F) * r / distance + dF_weight * dF_dcB;
  pair.ds_dcenter_A = -pair.ds_dcenter_B;
  pair.ds_drotation_A = dF_weight * dF_dwA;
  pair.ds_drotation_B = dF_weight * dF_dwB;
  return pair;
}

// The touching points of the bodies scaled by √F are c_A + (1−λ)P_A w = c_B − λ P_B w with G w = r,
// G = (1−λ)P_A + λP_B; scaling back by 1/√F about each centre gives h_A and h_B. P_A w and P_B w are
// passed in (for spheres they are ρ² w with w = r / g in closed form).
void set_points(PointWorldPair& pair, const Vec3& c_A, const Vec3& P_A_w, const Vec3& c_B, const Vec3& P_B_w,
                double lambda) {
  const double sqrt_F = std::sqrt(pair.F);
  pair.h_A = c_A + (1.0 - lambda) * P_A_w / sqrt_F;
  pair.h_B = c_B - lambda * P_B_w / sqrt_F;
}

PointWorldPair coincident(const Vec3& c_A, const Vec3& c_B) {
  PointWorldPair pair;
  pair.separation = -std::numeric_limits<double>::infinity();
  pair.h_A = c_A;
  pair.h_B = c_B;
  return pair;
}

}  // namespace

PointWorldPair point_world_spheres_separation(const Vec3& c_A, double rho_A, const Vec3& c_B, double rho_B) {
  const Vec3 r = c_B - c_A;
  if (r.isZero(0.0)) return coincident(c_A, c_B);
  // Closed form (docs/math.md §2.3c): G = ((1−λ)ρ_A² + λρ_B²) I, maximised at λ* = ρ_A/(ρ_A+ρ_B), where
  // F = |r|²/(ρ_A+ρ_B)²; a sphere's rotation changes nothing.
  const double rho = rho_A + rho_B;
  return from_contact_function(c_A, c_B, r.squaredNorm() / (rho * rho), 2.0 * r / (rho * rho), Vec3::Zero(),
                               Vec3::Zero());
}

PointWorldPair point_world_spheres(const Vec3& c_A, double rho_A, const Vec3& c_B, double rho_B) {
  PointWorldPair pair = point_world_spheres_separation(c_A, rho_A, c_B, rho_B);
  const Vec3 r = c_B - c_A;
  if (r.isZero(0.0)) return pair;  // coincident: the points are the centres
  const double lambda = rho_A / (rho_A + rho_B);
  const Vec3 w = r / ((1.0 - lambda) * rho_A * rho_A + lambda * rho_B * rho_B);
  set_points(pair, c_A, rho_A * rho_A * w, c_B, rho_B * rho_B * w, lambda);
  return pair;
}

PointWorldPair point_world_pair(const Ellipsoid& A, const Ellipsoid& B) {
  if (A.is_sphere() && B.is_sphere()) {
    return point_world_spheres(A.center(), A.max_semi_axis(), B.center(), B.max_semi_axis());
  }
  if ((B.center() - A.center()).isZero(0.0)) return coincident(A.center(), B.center());
  const geometry::PerramWertheim pw = geometry::perram_wertheim_contact(A, B);
  PointWorldPair pair = from_contact_function(A.center(), B.center(), pw.F, pw.dF_dcenter_B, pw.dF_drotation_A,
                                              pw.dF_drotation_B);
  const geometry::Mat3 P_A = A.shape_matrix();
  const geometry::Mat3 P_B = B.shape_matrix();
  const Vec3 w = ((1.0 - pw.lambda) * P_A + pw.lambda * P_B).llt().solve(Vec3(B.center() - A.center()));
  set_points(pair, A.center(), P_A * w, B.center(), P_B * w, pw.lambda);
  return pair;
}


}  // namespace ferry::navfn
