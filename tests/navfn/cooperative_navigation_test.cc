// The navigation function of a cooperative group (navfn/cooperative_navigation.h) on
// assets/scenarios/coop_transport.yaml: a1 and a2 hold the 1 m bar at its two ends, side by side
// with parallel arms (as in tests/dynamics/cooperative_group_test.cc), and transport it from bay_a
// to bay_b; a3 goes from cell_c to cell_d. Scene structure, the exempt pairs, the goal, and the
// analytic gradient against central differences.
#include "navfn/cooperative_navigation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "common/errors.h"
#include "gradient_check.h"
#include "scenario/scenario.h"

namespace ferry::navfn {
namespace {

using Eigen::VectorXd;
using geometry::Pose;
using geometry::Vec3;

constexpr int kA1 = 0, kA2 = 1, kA3 = 2, kBar = 0;

class GroupScene : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/coop_transport.yaml");
    bay_a_ = scenario_.region_index("bay_a");
    bay_b_ = scenario_.region_index("bay_b");
    for (int i = 0; i < 3; ++i) q_.push_back(scenario_.initial_configuration(i));
    for (int j = 0; j < 2; ++j) poses_.push_back(scenario_.initial_object_pose(j));
    // The group in bay_a: the holders 1 m apart along y at their parking x, arms horizontal, the
    // bar along world y between their end-effector origins.
    const double x = q_[kA1][0], y = (q_[kA1][1] + q_[kA2][1]) / 2;
    q_[kA1] = Eigen::Vector3d(x, y + 0.5, 0.0);
    q_[kA2] = Eigen::Vector3d(x, y - 0.5, 0.0);
    Pose X_WO = Pose::Identity();  // bar_1.0_along_y.urdf: its long axis is its frame's y axis
    X_WO.translation() = (end_effector(kA1, q_[kA1]) + end_effector(kA2, q_[kA2])) / 2;
    poses_[kBar] = X_WO;
    state_ = scenario_.initial_state();
    state_.grasp[kA1] = state_.grasp[kA2] = kBar;
    const int cell_c = scenario_.region_index("cell_c"), cell_d = scenario_.region_index("cell_d");
    round_ = {{scenario::ActionType::kTransport, kA1, kBar, bay_a_, bay_b_},
              {scenario::ActionType::kTransport, kA2, kBar, bay_a_, bay_b_},
              {scenario::ActionType::kGoto, kA3, -1, cell_c, cell_d}};
  }

  Vec3 end_effector(int agent, const VectorXd& q) const {
    const geometry::KinematicChain& chain = *scenario_.agents[agent].chain;
    return chain.link_poses(q)[chain.end_effector_link()].translation();
  }

  NavigationScene scene(NavigationOptions options = {}) const {
    options.kappa = scenario_.control.kappa;
    NavigationScene s = build_navigation_scene(scenario_, state_, round_, q_, poses_, options);
    normalize_gamma_at(s, moving_configurations(s, q_));
    return s;
  }

  scenario::Scenario scenario_;
  int bay_a_ = -1, bay_b_ = -1;
  std::vector<VectorXd> q_;
  std::vector<Pose> poses_;
  scenario::DiscreteState state_;
  scenario::Round round_;
};

TEST_F(GroupScene, TheGroupEntersAsItsHoldersWithTheObjectOnTheFirst) {
  const NavigationScene s = scene();
  ASSERT_EQ(s.agents.size(), 3u);
  const MovingAgent& first = s.agents[0];
  const MovingAgent& second = s.agents[1];
  EXPECT_EQ(first.agent, kA1);
  EXPECT_EQ(first.carried_name, "bar");
  EXPECT_EQ(first.group, 0);
  EXPECT_EQ(second.agent, kA2);
  EXPECT_EQ(second.carried_object, -1);  // the object's bodies once, with the first holder
  EXPECT_EQ(second.group, 0);
  EXPECT_EQ(s.agents[2].group, -1);
  // The goal coordinate: the bar's origin, moved by the offset between the bays.
  const Vec3 offset = scenario_.regions[bay_b_].ball.center - scenario_.regions[bay_a_].ball.center;
  EXPECT_LT((first.goal_point_W - (poses_[kBar].translation() + offset)).norm(), 1e-12);
  EXPECT_LT((second.goal_point_W - (end_effector(kA2, q_[kA2]) + offset)).norm(), 1e-12);
  // paper_agent.urdf: the base and boom (4 bodies) move with the base joints, the arm and the
  // end-effector (the rest) with θ; the grasp fixes the latter and the bar.
  const std::vector<geometry::EllipsoidId> ids = first.chain->ellipsoid_ids();
  const std::vector<bool> rigid = rigid_with_end_effector(*first.chain);
  ASSERT_EQ(first.grasp_fixed.size(), ids.size() + first.carried_ellipsoids_O.size());
  for (size_t b = 0; b < ids.size(); ++b) EXPECT_EQ(first.grasp_fixed[b], rigid[ids[b].link]) << b;
  EXPECT_TRUE(first.grasp_fixed.back());
  EXPECT_FALSE(first.grasp_fixed.front());
  EXPECT_EQ(second.grasp_fixed.size(), ids.size());
}

// The bar's ellipsoid (half-length 0.87 m, 0.37 m beyond each grasp point) contains the holders'
// end-effectors: as separate movers that is a contact, in the group the grasp fixes those pairs.
TEST_F(GroupScene, PairsTheGraspFixesAreExemptAndTheOthersStay) {
  NavigationOptions options;
  options.name_smallest_factor = true;
  const NavigationScene group = scene(options);
  const NavigationValue in_group = evaluate_navigation(group, moving_configurations(group, q_));
  EXPECT_FALSE(in_group.contact) << in_group.min_factor_pair;
  EXPECT_GT(in_group.phi, 0.0);
  EXPECT_LT(in_group.phi, 1.0);

  NavigationScene separate = group;
  for (MovingAgent& agent : separate.agents) agent.group = -1;
  const NavigationValue apart = evaluate_navigation(separate, moving_configurations(separate, q_));
  EXPECT_TRUE(apart.contact);
  EXPECT_NE(apart.min_factor_pair.find("bar"), std::string::npos) << apart.min_factor_pair;
  EXPECT_NE(apart.min_factor_pair.find("a2/"), std::string::npos) << apart.min_factor_pair;

  // Kept: a2's base pushed into the bar is a contact of the group too (its base is not rigid with the grasp).
  std::vector<VectorXd> q = moving_configurations(group, q_);
  q[1][0] += 0.55;  // a2's base under the bar
  const NavigationValue pushed = evaluate_navigation(group, q);
  EXPECT_TRUE(pushed.contact);
  EXPECT_NE(pushed.min_factor_pair.find("a2/"), std::string::npos) << pushed.min_factor_pair;
  EXPECT_NE(pushed.min_factor_pair.find("bar"), std::string::npos) << pushed.min_factor_pair;
}

TEST_F(GroupScene, TheGoalIsTheGroupTranslatedToTheGoalRegion) {
  const NavigationScene s = scene();
  std::vector<VectorXd> q;
  for (const MovingAgent& agent : s.agents) q.push_back(agent.q_goal);
  const NavigationValue at_goal = evaluate_navigation(s, q);
  EXPECT_FALSE(at_goal.contact);
  EXPECT_EQ(at_goal.phi, 0.0);
  // a smaller goal region does not take the group
  scenario::Scenario small = scenario_;
  small.regions[bay_b_].ball.radius = 0.9;
  EXPECT_THROW(build_navigation_scene(small, state_, round_, q_, poses_, {}), InputError);
}

// ∂φ/∂q of every holder and of a3 against central differences, at configurations where the kept
// pairs are active: the holders' bases 1 m apart (within the 1.1 m cutoff), a2's arm turned off the
// common line (the chain is not closed here: φ is a function of the stacked coordinates), a3 near the group.
TEST_F(GroupScene, GradientMatchesCentralDifferences) {
  const NavigationScene s = scene();
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checked = 0;
  double largest = 0;  // of a2's ∂φ/∂q
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<VectorXd> q = moving_configurations(s, q_);
    const Eigen::Vector3d shift(2.0 + unit(rng), 2.0 + unit(rng), 0.0);  // the group on its way
    q[0] += shift + Eigen::Vector3d(0.02 * unit(rng), 0.02 * unit(rng), 0.3 * unit(rng));
    q[1] += shift + Eigen::Vector3d(0.02 * unit(rng), 0.02 * unit(rng), 0.3 * unit(rng));
    q[2] << q[0][0] + 1.3 + 0.3 * unit(rng), q[0][1] + 0.5 * unit(rng), 0.5 * unit(rng);
    const NavigationValue value = evaluate_navigation(s, q);
    if (value.contact) continue;
    ++checked;
    SCOPED_TRACE("trial " + std::to_string(trial));
    test::expect_gradient_matches_central_differences(s, q, value, 1e-6, 1e-7, 1e-5);
    EXPECT_LT(value.min_factor, 1.0);  // some pair term is active
    largest = std::max(largest, value.gradient[1].cwiseAbs().maxCoeff());
  }
  EXPECT_GE(checked, 10);
  EXPECT_GT(largest, 1e-3);  // the tolerance is far below the gradient's size
}

}  // namespace
}  // namespace ferry::navfn
