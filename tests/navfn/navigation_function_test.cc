// The navigation function (5) on the paper's Fig. 2 scene: range, goal, analytic gradient against
// central differences, log-space against the naive formula, and contact reporting.
#include "navfn/navigation_function.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "gradient_check.h"
#include "navfn/point_world.h"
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

using test::expect_gradient_matches_central_differences;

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

// The strict verifier checks every pair of an agent's ellipsoids on distinct links not joined by one
// joint (docs/verification.md); (5) has no pair inside one rigid group or between groups joined by one
// movable joint. For the bundled agent the pairs the verifier adds are base–arm (the arm hangs from the
// boom, which is fixed to the base): the joint-limit factors keep θ inside [lower, upper], and over that
// whole range those pairs stay disjoint, so every trajectory (5) allows passes the verifier's rule.
TEST_F(Fig2Scene, PairsOnlyTheVerifierChecksStayDisjointWithinTheJointLimits) {
  const geometry::KinematicChain& chain = *scene_.agents[1].chain;
  const std::vector<geometry::EllipsoidId> ids = chain.ellipsoid_ids();
  std::set<std::pair<int, int>> adjacent;  // the verifier's exemption: links joined by one joint
  for (const geometry::Joint& joint : chain.joints()) adjacent.insert({joint.parent_link, joint.child_link});
  std::set<std::pair<int, int>> navfn_pairs(scene_.agents[1].self_pairs.begin(), scene_.agents[1].self_pairs.end());
  std::vector<std::pair<int, int>> verifier_only;
  for (size_t i = 0; i < ids.size(); ++i) {
    for (size_t j = i + 1; j < ids.size(); ++j) {
      const int a = ids[i].link, b = ids[j].link;
      if (a == b || adjacent.count({a, b}) || adjacent.count({b, a})) continue;
      if (!navfn_pairs.count({static_cast<int>(i), static_cast<int>(j)})) verifier_only.push_back({static_cast<int>(i), static_cast<int>(j)});
    }
  }
  ASSERT_FALSE(verifier_only.empty());  // base–arm
  const int theta = chain.num_positions() - 1;
  const geometry::Joint& joint = chain.joint_of_position(theta);
  double closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 1000; ++k) {
    VectorXd q = q0_[1];
    q[theta] = joint.lower + (joint.upper - joint.lower) * k / 1000.0;
    const std::vector<geometry::Ellipsoid> bodies = chain.posed_ellipsoids(chain.link_poses(q));
    for (const auto& [i, j] : verifier_only) closest = std::min(closest, point_world_pair(bodies[i], bodies[j]).separation);
  }
  EXPECT_GT(closest, 0.0);
}

TEST_F(Fig2Scene, PhiIsZeroExactlyAtTheGoalAndInUnitIntervalElsewhere) {
  std::vector<VectorXd> goal;
  for (const MovingAgent& agent : scene_.agents) goal.push_back(agent.q_goal);
  const NavigationValue at_goal = evaluate_navigation(scene_, goal);
  EXPECT_FALSE(at_goal.contact);
  EXPECT_EQ(at_goal.phi, 0.0);
  for (const VectorXd& g : at_goal.gradient) EXPECT_EQ(g.norm(), 0.0);

  const NavigationValue at_start = evaluate_navigation(scene_, moving_configurations(scene_, q0_));
  // The safety margin 1 − φ(q(0)) of Lemma 1 must be far above rounding (docs/math.md §8 R1).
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
    expect_gradient_matches_central_differences(scene_, q, value, 1e-6, 5e-9);
  }
  EXPECT_EQ(checked, 300);
  EXPECT_GT(active, 100);  // most checks include active obstacle terms, not only γ
}

TEST_F(Fig2Scene, JointLimitFactorsHaveAnalyticGradientsAndVanishAtTheLimits) {
  // a2 and a3 at their starts (far from everything) with θ near its URDF limits [−1.3, 1.9]; the base
  // limits ±100 m are never near. Against the same scene without joint-limit factors, log β differs by
  // exactly Σ log ψ(gap / 1 rad) over the limits within the cutoff.
  const geometry::Joint& theta = scene_.agents[1].chain->joint_of_position(2);
  ASSERT_EQ(theta.name, "theta");
  const double cutoff = scene_.options.joint_limit_cutoff;
  NavigationScene without_limits = scene_;
  without_limits.options.joint_limit_cutoff = 1e-300;
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> gap(0.02, 0.25);  // rad from the limit; beyond the cutoff: factor 1
  std::uniform_int_distribution<int> side(0, 1);
  int active = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<VectorXd> q = moving_configurations(scene_, q0_);
    double expected_log_factors = 0;
    for (size_t a = 1; a < q.size(); ++a) {
      q[a][2] = side(rng) ? theta.upper - gap(rng) : theta.lower + gap(rng);
      for (const double distance : {q[a][2] - theta.lower, theta.upper - q[a][2]}) {
        expected_log_factors += std::log(saturate(distance, cutoff).value);
      }
    }
    const NavigationValue value = evaluate_navigation(scene_, q);
    ASSERT_FALSE(value.contact);
    EXPECT_NEAR(value.log_beta - evaluate_navigation(without_limits, q).log_beta, expected_log_factors, 1e-12);
    active += expected_log_factors < 0;
    // h = 1e-6 rad: with every gap ≥ 0.02 rad the factor ψ ≥ 0.27 and the third derivative of log ψ is
    // below ~1e5, so the truncation error of φ's central difference stays below ~1e-8; rounding ≈ 2e-10.
    expect_gradient_matches_central_differences(scene_, q, value, 1e-6, 2e-8);
  }
  EXPECT_GT(active, 150);

  // Towards a limit, φ rises to 1 (β → 0): V < Φ₀ of Lemma 1 keeps θ strictly inside.
  std::vector<VectorXd> q = moving_configurations(scene_, q0_);
  double previous_phi = 0;
  for (const double distance : {0.3, 0.1, 1e-2, 1e-4, 1e-8}) {
    q[1][2] = theta.upper - distance;
    const NavigationValue value = evaluate_navigation(scene_, q);
    EXPECT_GT(value.phi, previous_phi) << distance;
    previous_phi = value.phi;
  }
  EXPECT_GT(previous_phi, 0.999);
  // At or past a limit the factor is ≤ 0: a contact naming the joint, never multiplied through.
  q[1][2] = theta.upper + 1e-3;
  const NavigationValue past = evaluate_navigation(scene_, q);
  EXPECT_TRUE(past.contact);
  EXPECT_EQ(past.phi, 1.0);
  EXPECT_EQ(past.min_factor_pair, "a2 joint theta – upper limit 1.9");
  EXPECT_NEAR(past.min_factor_separation, -1e-3, 1e-12);
}

TEST_F(Fig2Scene, EscapeGoalMetricLeansLeftLowersPhiAndKeepsTheAnalyticGradient) {
  // M is symmetric with eigenvalues {a, 1, 1}: 0 < M ≤ I, so eᵀMe ≤ |e|² and the goal stays the minimum.
  const double a = 0.3;
  const geometry::Mat3 M = escape_goal_metric(geometry::Vec3(2, 0, 0.5), a);  // heading +x (z ignored)
  EXPECT_LT((M - M.transpose()).norm(), 1e-15);
  const Eigen::Vector3d eigenvalues = Eigen::SelfAdjointEigenSolver<geometry::Mat3>(M).eigenvalues();
  EXPECT_NEAR(eigenvalues[0], a, 1e-15);
  EXPECT_NEAR(eigenvalues[1], 1.0, 1e-15);
  EXPECT_NEAR(eigenvalues[2], 1.0, 1e-15);
  // The pull M·heading leans (1 − a)/2 to the left (+y for a heading +x): head-on agents swerve apart.
  const geometry::Vec3 pull = M * geometry::Vec3::UnitX();
  EXPECT_NEAR(pull.x(), (1 + a) / 2, 1e-15);
  EXPECT_NEAR(pull.y(), (1 - a) / 2, 1e-15);

  NavigationScene escaped = scene_;
  std::mt19937_64 rng(31);
  int checked = 0;
  for (int trial = 0; trial < 2000 && checked < 100; ++trial) {
    const std::vector<VectorXd> q = clustered(rng, 0.6);
    for (size_t k = 0; k < escaped.agents.size(); ++k) {
      escaped.agents[k].goal_metric = escape_goal_metric(escaped.agents[k].goal_point_W - tracked_point(escaped.agents[k], q[k]), a);
    }
    const NavigationValue plain = evaluate_navigation(scene_, q);
    const NavigationValue value = evaluate_navigation(escaped, q);
    if (value.contact || value.min_factor < 0.05) continue;
    ++checked;
    EXPECT_LE(value.gamma, plain.gamma);  // switching the metric on can only lower γ, φ and V
    EXPECT_LE(value.phi, plain.phi);
    expect_gradient_matches_central_differences(escaped, q, value, 1e-6, 5e-9);
  }
  EXPECT_EQ(checked, 100);
}

// The plateau floor of normalize_gamma_at (docs/control.md): at the Fig. 2 start β = 0.18, above the
// default floor 0.1, so γ = 1 there; with a floor of 0.5 the normalization leaves β/γ^κ = 0.5 instead
// (γ < 1): φ is lower (V starts lower, still below Φ₀) and its pull |∇φ| larger.
TEST_F(Fig2Scene, PlateauFloorLowersGammaOnlyWhereBetaIsBelowIt) {
  const std::vector<VectorXd> q = moving_configurations(scene_, q0_);
  const NavigationValue plain = evaluate_navigation(scene_, q);
  ASSERT_GT(std::exp(plain.log_beta), scene_.options.plateau_floor);
  EXPECT_EQ(plain.gamma, 1.0);

  NavigationScene floored = scene_;
  floored.options.plateau_floor = 0.5;
  normalize_gamma_at(floored, q);
  const NavigationValue value = evaluate_navigation(floored, q);
  EXPECT_LT(value.gamma, 1.0);
  EXPECT_NEAR(std::exp(value.log_beta) / std::pow(value.gamma, floored.options.kappa), 0.5, 1e-12);
  EXPECT_LT(value.phi, plain.phi);
  double pull = 0, plain_pull = 0;
  for (size_t a = 0; a < q.size(); ++a) {
    pull += value.gradient[a].squaredNorm();
    plain_pull += plain.gradient[a].squaredNorm();
  }
  EXPECT_GT(pull, plain_pull);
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
      // ∇φ = (γ^κ+β)^(−1−1/κ) [β∇γ − (γ/κ)∇β], ∇β = β Σ∇log β_j (docs/math.md §1.3).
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
