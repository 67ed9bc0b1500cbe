// The lever-arm displacement bound of strict mode (verify/internal/body_model.h) must hold for every
// pair of configurations: no point of an ellipsoid moves farther than Σ_j lever_j |Δq_j|.
#include "verify/internal/body_model.h"

#include <gtest/gtest.h>

#include <random>

#include "scenario/scenario.h"

namespace ferry::verify::internal {
namespace {

TEST(BodyModel, DisplacementBoundHoldsForRandomMotions) {
  const scenario::Scenario s =
      scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_transitions.yaml");
  const BodyModel model(s);
  const geometry::KinematicChain& chain = *s.agents[0].chain;
  std::mt19937_64 rng(20170709);  // seed logged by gtest on failure via the test name
  std::uniform_real_distribution<double> position(-3.0, 3.0), angle(-1.3, 1.9), step(-1.0, 1.0);
  const std::vector<geometry::EllipsoidId> ids = chain.ellipsoid_ids();
  double tightest = 0;  // largest ratio observed displacement / bound
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::VectorXd q0(3), q1(3);
    q0 << position(rng), position(rng), angle(rng);
    q1 = q0 + Eigen::Vector3d(step(rng), step(rng), 2 * step(rng));
    const Eigen::VectorXd deviation = (q1 - q0).cwiseAbs();
    const std::vector<geometry::Pose> X0 = chain.link_poses(q0), X1 = chain.link_poses(q1);
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const Element& element = model.elements()[model.agent_first(0) + static_cast<int>(k)];
      const geometry::Ellipsoid& E_L = chain.links()[ids[k].link].ellipsoids_L[ids[k].index];
      const double bound = element_displacement_bound(element.levers, q0, deviation);
      // The centre and the six axis extremes of the ellipsoid, all points of the solid.
      for (int a = -1; a < 3; ++a) {
        for (double sign : {-1.0, 1.0}) {
          if (a < 0 && sign > 0) continue;
          geometry::Vec3 p_L = E_L.center();
          if (a >= 0) p_L += sign * E_L.semi_axes()[a] * E_L.rotation().col(a);
          const double moved = (X1[ids[k].link] * p_L - X0[ids[k].link] * p_L).norm();
          // 1e-12 m: rounding of the two forward kinematics evaluations.
          EXPECT_LE(moved, bound + 1e-12) << "trial " << trial << " ellipsoid " << k;
          if (bound > 0) tightest = std::max(tightest, moved / bound);
        }
      }
    }
  }
  // The bound is not vacuous: some motion comes within 30 % of it (pure translations reach 100 %).
  EXPECT_GT(tightest, 0.7);
}

}  // namespace
}  // namespace ferry::verify::internal
