// The navigation function (5) on the paper's Fig. 2 scene: range, goal, analytic gradient against
// central differences, log-space against the naive formula, and contact reporting.
#include "navfn/navigation_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scenario/scenario.h"

namespace ferry::navfn {
namespace {

using Eigen::VectorXd;

class Fig2Scene : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_transitions.yaml");
    for (size_t i = 0; i < scenario_.agents.size(); ++i) q0_.push_back(scenario_.initial_configuration(static_cast<int>(i)));
    for (size_t j = 0; j < scenario_.objects.size(); ++j) poses_.push_back(scenario_.initial_object_pose(static_cast<int>(j)));
    NavigationOptions options;
    options.kappa = scenario_.control.kappa;
    scene_ = build_navigation_scene(scenario_, scenario_.initial_state(), scenario_.rounds.at(0), q0_, poses_, options);
    normalize_gamma_at(scene_, moving_configurations(scene_, q0_));  // as the round executor does
  }

  // A configuration with a2 placed near a1 (within `radius` m of it) and random arm angles, so that
  // pair terms between them are active; the other agent keeps its start.
  std::vector<VectorXd> clustered(std::mt19937_64& rng, double radius) const {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_real_distribution<double> angle(-1.2, 1.8);  // inside the URDF limits [−1.3, 1.9]
    std::vector<VectorXd> q = moving_configurations(scene_, q0_);
    q[0] << unit(rng) * 3, unit(rng) * 3, angle(rng);
    q[1] << q[0][0] + 0.7 + radius * unit(rng), q[0][1] + radius * unit(rng), angle(rng);
    q[2][2] = angle(rng);
    return q;
  }

  scenario::Scenario scenario_;
  std::vector<VectorXd> q0_;
  std::vector<geometry::Pose> poses_;
  NavigationScene scene_;
};

TEST_F(Fig2Scene, ObstacleListsFollowSection41) {
  ASSERT_EQ(scene_.agents.size(), 3u);
  EXPECT_EQ(scene_.agents[0].carried_name, "o1");  // the transported object is part of a1
  EXPECT_TRUE(scene_.obstacles.empty());            // no idle agent, no free object
  for (const MovingAgent& agent : scene_.agents) {
    EXPECT_EQ(agent.avoided_regions.size(), 2u);  // all regions except start and goal
    for (int region : agent.avoided_regions) {
      EXPECT_NE(region, agent.start_region);
      EXPECT_NE(region, agent.goal_region);
    }
  }
  // Base and boom are one rigid group, adjacent to the arm across θ: no self pair of links; the carried
  // cube must avoid the base sphere and the two boom spheres.
  EXPECT_TRUE(scene_.agents[1].self_pairs.empty());
  EXPECT_EQ(scene_.agents[0].self_pairs.size(), 3u);
}

TEST_F(Fig2Scene, PhiIsZeroExactlyAtTheGoalAndInUnitIntervalElsewhere) {
  std::vector<VectorXd> goal;
  for (const MovingAgent& agent : scene_.agents) goal.push_back(agent.q_goal);
  const NavigationValue at_goal = evaluate_navigation(scene_, goal);
  EXPECT_FALSE(at_goal.contact);
  EXPECT_EQ(at_goal.phi, 0.0);
  for (const VectorXd& g : at_goal.gradient) EXPECT_EQ(g.norm(), 0.0);

  const NavigationValue at_start = evaluate_navigation(scene_, moving_configurations(scene_, q0_));
  // The safety margin 1 − φ(q(0)) of Lemma 1 must be far above rounding (math.md §8 R1).
  EXPECT_GT(at_start.one_minus_phi, 1e-3);

  std::mt19937_64 rng(5);
  int free_samples = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const NavigationValue value = evaluate_navigation(scene_, clustered(rng, 0.6));
    if (value.contact) {
      EXPECT_EQ(value.phi, 1.0);
      continue;
    }
    ++free_samples;
    EXPECT_GE(value.phi, 0.0);
    EXPECT_LT(value.phi, 1.0);
    EXPECT_NEAR(value.one_minus_phi, 1.0 - value.phi, 1e-15);
  }
  EXPECT_GT(free_samples, 500);
}

TEST_F(Fig2Scene, AnalyticGradientMatchesCentralDifferences) {
  std::mt19937_64 rng(17);
  int checked = 0, active = 0;
  for (int trial = 0; trial < 4000 && checked < 300; ++trial) {
    std::vector<VectorXd> q = clustered(rng, 0.6);
    const NavigationValue value = evaluate_navigation(scene_, q);
    // Well-scaled region: every factor away from contact (≥ 0.05: the smallest separation is at
    // least ~1/60 of the cutoff), so φ's third derivatives stay moderate.
    if (value.contact || value.min_factor < 0.05) continue;
    ++checked;
    active += value.min_factor < 1.0;
    // h = 1e-6 (m or rad). Truncation h²/6·|φ'''|: with every factor ψ ≥ 0.05, φ''' ≲ (ψ'/ψ)³/r_0³ ≤
    // (3/(u_c·0.05))³/r_0³ ≈ 2e2 m⁻³ for u_c = 0.1, giving ≲ 4e-11; rounding ε·φ/h ≈ 2e-10.
    // Tolerance 5e-9 + 1e-6 relative keeps a factor ≥ 10.
    const double h = 1e-6;
    for (size_t a = 0; a < q.size(); ++a) {
      for (int j = 0; j < q[a].size(); ++j) {
        std::vector<VectorXd> plus = q, minus = q;
        plus[a][j] += h;
        minus[a][j] -= h;
        const double fd = (evaluate_navigation(scene_, plus).phi - evaluate_navigation(scene_, minus).phi) / (2 * h);
        EXPECT_NEAR(value.gradient[a][j], fd, 5e-9 + 1e-6 * std::abs(fd)) << "agent " << a << " coordinate " << j;
      }
    }
  }
  EXPECT_EQ(checked, 300);
  EXPECT_GT(active, 100);  // most checks include active obstacle terms, not only γ
}

TEST_F(Fig2Scene, LogSpaceAgreesWithTheNaiveFormulaWhereItIsRepresentable) {
  std::mt19937_64 rng(23);
  const double kappa = scene_.options.kappa;
  int compared = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const std::vector<VectorXd> q = clustered(rng, 0.6);
    const NavigationValue value = evaluate_navigation(scene_, q);
    if (value.contact) continue;
    const double gamma = value.gamma;
    const double beta = std::exp(value.log_beta);
    const double denominator = std::pow(gamma, kappa) + beta;
    ASSERT_TRUE(std::isfinite(denominator) && denominator > 0);  // representable in this regime
    ++compared;
    const double phi_naive = gamma / std::pow(denominator, 1.0 / kappa);
    // Both evaluate the same closed form; log/exp round trips cost a few ulps each.
    EXPECT_NEAR(value.phi, phi_naive, 1e-13);
    for (size_t a = 0; a < q.size(); ++a) {
      // ∇φ = (γ^κ+β)^(−1−1/κ) [β∇γ − (γ/κ)∇β], ∇β = β Σ∇log β_j (math.md §1.3).
      const VectorXd naive = std::pow(denominator, -1.0 - 1.0 / kappa) *
                             (beta * value.gradient_gamma[a] - (gamma / kappa) * beta * value.gradient_log_beta[a]);
      EXPECT_LE((value.gradient[a] - naive).norm(), 1e-12 * (1.0 + naive.norm()));
    }
  }
  EXPECT_GT(compared, 100);
}

TEST_F(Fig2Scene, LogSpaceStaysFiniteWhereTheNaiveFormulaOverflows) {
  // γ scaled up by 1e4 far from the goal (as if lengths were not normalized): γ^κ overflows for κ = 200.
  NavigationScene scene = scene_;
  scene.options.kappa = 200;
  scene.options.gamma_scale = 1e-4;
  const NavigationValue value = evaluate_navigation(scene, moving_configurations(scene, q0_));
  ASSERT_FALSE(value.contact);
  EXPECT_TRUE(std::isinf(std::pow(value.gamma, scene.options.kappa)));  // the naive form fails here
  EXPECT_GT(value.phi, 0.99);  // the true φ is ≈ 1, not the naive 0
  EXPECT_LE(value.phi, 1.0);
  EXPECT_LE(value.log_phi, 0.0);
  EXPECT_GE(value.one_minus_phi, 0.0);  // ≈ β/(κγ^κ), below the smallest double here
  for (const VectorXd& g : value.gradient) EXPECT_TRUE(g.allFinite());
}

TEST_F(Fig2Scene, ContactIsReportedWithThePairNeverMultipliedThrough) {
  std::vector<VectorXd> q = moving_configurations(scene_, q0_);
  q[1].head<2>() = q[0].head<2>() + Eigen::Vector2d(0.3, 0.0);  // a2's base overlaps a1's base
  NavigationValue value = evaluate_navigation(scene_, q);
  EXPECT_TRUE(value.contact);
  EXPECT_EQ(value.phi, 1.0);
  EXPECT_LE(value.min_factor, 0.0);
  EXPECT_NE(value.min_factor_pair.find("a1/"), std::string::npos) << value.min_factor_pair;
  EXPECT_NE(value.min_factor_pair.find("a2/"), std::string::npos) << value.min_factor_pair;
  for (const VectorXd& g : value.gradient) EXPECT_EQ(g.norm(), 0.0);

  // Two overlaps at once (an even number of negative factors) must not look like free space.
  q[2].head<2>() = q[0].head<2>() + Eigen::Vector2d(-0.3, 0.0);
  value = evaluate_navigation(scene_, q);
  EXPECT_TRUE(value.contact);
  EXPECT_EQ(value.phi, 1.0);

  // Entering a region that is not the agent's start or goal: a3's base inside pi2, clear of a2 there.
  q = moving_configurations(scene_, q0_);
  q[2].head<2>() = scenario_.regions[scenario_.region_index("pi2")].ball.center.head<2>() + Eigen::Vector2d(0.3, -0.7);
  value = evaluate_navigation(scene_, q);
  EXPECT_TRUE(value.contact);
  EXPECT_NE(value.min_factor_pair.find("region pi2"), std::string::npos) << value.min_factor_pair;
}

// The round executor evaluates (5) through a NavigationEvaluator that keeps its working memory from
// step to step: it must give exactly what evaluate_navigation gives, whatever was evaluated before
// (contacts included) and after a change of the scene's options.
TEST_F(Fig2Scene, EvaluatorRepeatsEvaluateNavigationBitForBit) {
  std::mt19937_64 rng(11);
  NavigationEvaluator evaluator(scene_);
  int contacts = 0;
  for (int k = 0; k < 200; ++k) {
    const std::vector<VectorXd> q = clustered(rng, k % 2 == 0 ? 0.3 : 1.5);
    if (k == 100) scene_.options.gamma_scale *= 2;
    const NavigationValue expected = evaluate_navigation(scene_, q);
    const NavigationValue& value = evaluator.evaluate(q);
    contacts += expected.contact;
    ASSERT_EQ(value.contact, expected.contact) << k;
    // Exact comparisons (NaN-free here): the same arithmetic in the same order.
    EXPECT_EQ(value.phi, expected.phi) << k;
    EXPECT_EQ(value.one_minus_phi, expected.one_minus_phi) << k;
    EXPECT_EQ(value.log_phi, expected.log_phi) << k;
    EXPECT_EQ(value.gamma, expected.gamma) << k;
    EXPECT_EQ(value.log_beta, expected.log_beta) << k;
    EXPECT_EQ(value.min_factor, expected.min_factor) << k;
    EXPECT_EQ(value.min_factor_pair, expected.min_factor_pair) << k;
    EXPECT_EQ(value.min_factor_separation, expected.min_factor_separation) << k;
    EXPECT_EQ(value.num_factors, expected.num_factors) << k;
    ASSERT_EQ(value.gradient.size(), expected.gradient.size());
    for (size_t a = 0; a < expected.gradient.size(); ++a) {
      EXPECT_EQ(value.gradient[a], expected.gradient[a]) << k;
      EXPECT_EQ(value.gradient_gamma[a], expected.gradient_gamma[a]) << k;
      EXPECT_EQ(value.gradient_log_beta[a], expected.gradient_log_beta[a]) << k;
    }
  }
  EXPECT_GT(contacts, 0);    // both outcomes were exercised
  EXPECT_LT(contacts, 200);
}

}  // namespace
}  // namespace ferry::navfn
