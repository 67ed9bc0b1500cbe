// The verifier on cooperative groups (issue 19, item 3): two paper agents grasp a 1 m bar together,
// carry it from bay_a to bay_b and release it (tests/verify/data/coop_pair.yaml). The trajectories are
// built from the scenario's models by forward kinematics: each holder's end-effector frame origin at
// its grasp point, the bar rigid with both. The clean run passes; each planted fault is caught with its
// clause and bodies.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "synthetic_trajectory.h"
#include "verify/verifier.h"

namespace ferry::verify {
namespace {

using geometry::Pose;
using geometry::Vec3;
using scenario::ActionType;
using scenario::Scenario;
using scenario::Trajectory;
using scenario::TrajectorySample;
using testing::AgentMotion;

constexpr int kA1 = 0, kA2 = 1, kBar = 0;
// Round times (s): joint grasp [0, 3], joint transport [3, 13], joint release [13, 15].
constexpr double kTransportStart = 3, kTransportEnd = 13, kEnd = 15;
// Minimum-jerk paths of ≥ 2 s: the grasp round's arm swing peaks near 3.6 rad/s², so this holds.
constexpr double kAssumedAcceleration = 15.0;

const Scenario& pair() {
  static const Scenario s = scenario::load_scenario(std::string(FERRY_SOURCE_DIR) + "/tests/verify/data/coop_pair.yaml");
  return s;
}

Pose end_effector(const Scenario& s, int agent, const Eigen::VectorXd& q) {
  const geometry::KinematicChain& chain = *s.agents[agent].chain;
  return chain.link_poses(q)[chain.end_effector_link()];
}

// The configuration that puts agent i's end-effector frame origin at p_W: θ by bisection on the
// end-effector's height (monotone over the arm's lower half), then the base under it.
Eigen::VectorXd reaching(const Scenario& s, int agent, const Vec3& p_W) {
  double low = -1.3, high = 0.0;  // θ: the arm down ... level
  for (int step = 0; step < 100; ++step) {
    const double mid = 0.5 * (low + high);
    const double z = end_effector(s, agent, Eigen::Vector3d(0, 0, mid)).translation().z();
    (z > p_W.z() ? high : low) = mid;
  }
  const double theta = 0.5 * (low + high);
  const Vec3 offset = end_effector(s, agent, Eigen::Vector3d(0, 0, theta)).translation();
  return Eigen::Vector3d(p_W.x() - offset.x(), p_W.y() - offset.y(), theta);
}

// What a planted fault changes in the clean run.
struct Fault {
  double slip_speed = 0;      ///< m/s: a2's base slides along x from t = 5 s in the transport
  double grasp_offset = 0;    ///< m: a2 reaches this far (along x) from its grasp point all along
  double bar_spin = 0;        ///< rad/s: the bar turns about its vertical axis in the grasp from t = 5 s
  bool a2_left_behind = false;  ///< a2's grasp column empty in the transport and a2 stays in bay_a
  double transport_share = 1;   ///< fraction of the bay_a → bay_b distance the group travels
};

struct GroupRun {
  Trajectory trajectory;
  std::vector<scenario::Round> rounds;
};

GroupRun cooperative_run(const Fault& fault = {}) {
  const Scenario& s = pair();
  const int bay_a = s.region_index("bay_a"), bay_b = s.region_index("bay_b");
  const Pose X_WO0 = s.objects[kBar].rest_pose(s.regions[bay_a]);
  // a1 stands at the +y end (grasps[1] = (0, 0.5, 0)), a2 at the −y end.
  const std::vector<Pose>& grasps = s.objects[kBar].grasps;
  Eigen::VectorXd hold1 = reaching(s, kA1, X_WO0 * grasps[1].translation());
  Eigen::VectorXd hold2 = reaching(s, kA2, X_WO0 * grasps[0].translation());
  hold2[0] += fault.grasp_offset;
  const Vec3 shift = fault.transport_share * (s.regions[bay_b].ball.center - s.regions[bay_a].ball.center);
  auto moved = [&](const Eigen::VectorXd& q) {
    Eigen::VectorXd out = q;
    out[0] += shift.x();
    out[1] += shift.y();
    return out;
  };
  const std::vector<AgentMotion> grasp_motion = {{s.initial_configuration(kA1), hold1, 0, 2, 0},
                                                 {s.initial_configuration(kA2), hold2, 0, 2, 0}};
  const std::vector<AgentMotion> transport_motion = {
      {hold1, moved(hold1), kTransportStart, kTransportEnd, 0},
      {hold2, fault.a2_left_behind ? hold2 : moved(hold2), kTransportStart, kTransportEnd, 0}};
  GroupRun run;
  run.rounds = s.rounds;
  for (double t : testing::uniform_times(0, kEnd, 0.002)) {
    TrajectorySample sample;
    sample.t = t;
    sample.round = t < kTransportStart ? 0 : t < kTransportEnd ? 1 : 2;
    const std::vector<AgentMotion>& motion = sample.round == 0 ? grasp_motion : transport_motion;
    for (int i : {kA1, kA2}) {
      Eigen::VectorXd q, qd;
      testing::agent_state(s.agents[i], motion[i], t, q, qd);
      if (i == kA2 && fault.slip_speed > 0 && t > 5 && sample.round == 1) {
        q[0] += fault.slip_speed * (t - 5);
        qd[0] += fault.slip_speed;
      }
      sample.q.push_back(q);
      sample.qd.push_back(qd);
      // A joint grasp: both in round 0, a2 a little after a1; a joint release at 14 s.
      const bool holding = t >= (i == kA1 ? 2.5 : 2.6) && t < 14;
      sample.grasp.push_back(holding && !(i == kA2 && fault.a2_left_behind && sample.round == 1) ? kBar : -1);
    }
    // The bar rests until the grasp, then rides on a1's end-effector (rigid with a2's too).
    Pose X_WO = X_WO0;
    if (sample.round >= 1) {
      X_WO = end_effector(s, kA1, sample.q[kA1]) * end_effector(s, kA1, hold1).inverse() * X_WO0;
      if (fault.bar_spin > 0 && t > 5 && sample.round == 1)
        X_WO.linear() = X_WO.linear() * Eigen::AngleAxisd(fault.bar_spin * (t - 5), Vec3::UnitZ()).toRotationMatrix();
    }
    sample.object_pose.push_back(X_WO);
    run.trajectory.samples.push_back(sample);
  }
  // φ and V as a controller obeying Lemma 1 records them (synthetic_trajectory.h), per round.
  const double potential_scale = s.control.k * s.workspace.radius;
  for (TrajectorySample& sample : run.trajectory.samples) {
    sample.V = potential_scale * 0.9 - 0.01 * sample.t;
    sample.phi = (sample.V - testing::kinetic_energy(s, run.rounds[sample.round], sample)) / potential_scale;
  }
  return run;
}

Report check(const GroupRun& run, bool strict, double acceleration = kAssumedAcceleration) {
  Options options;
  options.strict = strict;
  options.max_joint_acceleration = acceleration;
  return verify(pair(), run.trajectory, run.rounds, options);
}

bool names(const Violation& v, const std::string& name) {
  return std::any_of(v.bodies.begin(), v.bodies.end(), [&](const BodyPart& p) { return p.name == name; });
}
int count(const Report& report, const std::string& clause, const std::string& body = "") {
  return static_cast<int>(std::count_if(report.violations.begin(), report.violations.end(), [&](const Violation& v) {
    return v.clause == clause && (body.empty() || names(v, body));
  }));
}

TEST(VerifierCooperative, CleanGroupPassesInBothModes) {
  const GroupRun run = cooperative_run();
  const Report sample = check(run, false);
  EXPECT_TRUE(sample.pass) << report_summary(sample);
  ASSERT_EQ(sample.rounds.size(), 3u);
  // The holders' bases and booms pass the bar's ellipsoid, and each other, clear (self-contact and
  // agent-agent pairs are checked; only each holder's end-effector body is exempt against the bar).
  EXPECT_GT(sample.rounds[1].min_clearance.self_contact, 0.0);
  EXPECT_GT(sample.rounds[1].min_clearance.agent_agent, 0.0);
  EXPECT_LT(sample.rounds[1].min_clearance.agent_agent, 1.0);
  EXPECT_GT(sample.rounds[1].min_clearance.region_boundary, 0.0);
  EXPECT_EQ(sample.rounds[1].lyapunov, "checked (5000 samples)");
  const Report strict = check(run, true);
  EXPECT_TRUE(strict.pass) << report_summary(strict);
  for (const RoundReport& round : strict.rounds) EXPECT_EQ(round.intervals_failed, 0);
}

TEST(VerifierCooperative, DerivedAccelerationBoundDoesNotCoverAClosedChain) {
  // §3.1's bound assumes only an agent's own torques act on it; a holder of a cooperative object is
  // also pushed by the other holders, so strict mode proves nothing between its samples without an
  // assumed bound.
  GroupRun run = cooperative_run();
  for (std::size_t i = 0; i < pair().agents.size(); ++i) run.trajectory.effort_limits.push_back(Eigen::Vector3d(1000, 1000, 100));
  const Report strict = check(run, true, 0.0);
  EXPECT_EQ(strict.verdict, Verdict::kUnproven) << report_summary(strict);
  EXPECT_TRUE(strict.violations.empty()) << report_summary(strict);
  bool cooperative_reason = false;
  for (const Violation& v : strict.unproven)
    if (v.clause == "acceleration-bound" && v.detail.find("cooperative object") != std::string::npos) cooperative_reason = true;
  EXPECT_TRUE(cooperative_reason) << report_summary(strict);
}

// With the closing constraints' clamp recorded (as Ferry's plant writes it for this bar: its weight
// on each row, the pivots 1 m apart), the derived bound covers both holders
// (docs/verification.md §3.1, closed chains): the clean run passes strict mode without an assumed bound.
void record_closing_limits(Trajectory& trajectory) {
  for (std::size_t i = 0; i < pair().agents.size(); ++i) trajectory.effort_limits.push_back(Eigen::Vector3d(1000, 1000, 100));
  trajectory.closing_force_limit = pair().objects[kBar].chain->total_mass() * 9.81;
  trajectory.closing_pivot_reach = 1.0;
}

TEST(VerifierCooperative, DerivedBoundWithTheClosingClampProvesTheClosedChain) {
  GroupRun run = cooperative_run();
  record_closing_limits(run.trajectory);
  const Report strict = check(run, true, 0.0);
  EXPECT_TRUE(strict.pass) << report_summary(strict);
  for (const RoundReport& round : strict.rounds) EXPECT_EQ(round.intervals_failed, 0);
  bool closing_basis = false;
  for (const std::string& bound : strict.bounds) closing_basis = closing_basis || bound.find("closing constraints' wrenches") != std::string::npos;
  EXPECT_TRUE(closing_basis) << report_summary(strict);
}

// The closed-chain bound still rejects what the model cannot do: a2's base speed jumps by 2 m/s
// between two samples 2 ms apart in the transport (1000 m/s², above its bound of a few hundred).
TEST(VerifierCooperative, HolderAccelerationAboveTheClosedChainBoundContradictsTheModel) {
  GroupRun run = cooperative_run();
  record_closing_limits(run.trajectory);
  for (TrajectorySample& sample : run.trajectory.samples)
    if (sample.t > 6.0 - 1e-9) sample.qd[kA2][0] += 2.0;  // from 6 s on; the position is not changed
  const Report strict = check(run, true, 0.0);
  EXPECT_FALSE(strict.pass) << report_summary(strict);
  bool contradiction = false;
  for (const Violation& v : strict.unproven)
    contradiction = contradiction || (v.clause == "acceleration-bound" && names(v, "a2") &&
                                      v.detail.find("contradict the model") != std::string::npos && v.t_first < 6.0 + 1e-9 &&
                                      v.t_last > 6.0 - 0.003);
  EXPECT_TRUE(contradiction) << report_summary(strict);
}

TEST(VerifierCooperative, HolderSlippingOffItsGraspPoint) {
  Fault fault;
  fault.slip_speed = 0.01;  // 1 cm/s: 1 mm off after 0.1 s
  const Report report = check(cooperative_run(fault), false);
  EXPECT_EQ(report.verdict, Verdict::kFail);
  EXPECT_EQ(count(report, "grasp-point", "a2"), 1) << report_summary(report);
  EXPECT_EQ(count(report, "grasp-point", "a1"), 0) << report_summary(report);
  EXPECT_EQ(count(report, "grasp-rigidity", "a2"), 1) << report_summary(report);
  for (const Violation& v : report.violations)
    if (v.clause == "grasp-point") {
      EXPECT_NEAR(v.t_first, 5.102, 0.003);
      EXPECT_EQ(v.quantity, "grasp point distance");
    }
}

TEST(VerifierCooperative, HolderAtTheWrongPlaceOnTheObject) {
  // 5 mm from its grasp point from the grasp on, rigidly: grasp integrity fails, rigidity holds.
  Fault fault;
  fault.grasp_offset = 0.005;
  const Report report = check(cooperative_run(fault), false);
  EXPECT_EQ(report.verdict, Verdict::kFail);
  EXPECT_EQ(count(report, "grasp-point", "a2"), 1) << report_summary(report);
  EXPECT_EQ(count(report, "grasp-rigidity"), 0) << report_summary(report);
  for (const Violation& v : report.violations)
    if (v.clause == "grasp-point") {
      EXPECT_NEAR(v.value, -0.005, 1e-9);
    }
}

TEST(VerifierCooperative, SecondHolderTouchingTheObjectAwayFromItsGrasp) {
  // a2 (not the bar's carrier for the contact rules, a1 is) stands 0.3 m closer: its base meets the
  // bar from its grasp on. Only its end-effector's body is exempt against the object it holds.
  Fault fault;
  fault.grasp_offset = 0.3;
  const Report report = check(cooperative_run(fault), false);
  EXPECT_EQ(report.verdict, Verdict::kFail);
  bool base_contact = false;
  for (const Violation& v : report.violations)
    if (v.clause == "self-contact" && names(v, "a2") && names(v, "bar"))
      base_contact = base_contact || v.bodies[0].link == "base";
  EXPECT_TRUE(base_contact) << report_summary(report);
  EXPECT_EQ(count(report, "self-contact", "a1"), 0) << report_summary(report);
}

TEST(VerifierCooperative, ObjectRotatingInTheGrasp) {
  Fault fault;
  fault.bar_spin = 0.01;  // rad/s about the bar's vertical axis
  const Report report = check(cooperative_run(fault), false);
  EXPECT_EQ(report.verdict, Verdict::kFail);
  EXPECT_EQ(count(report, "grasp-rigidity", "a1"), 1) << report_summary(report);
  EXPECT_EQ(count(report, "grasp-rigidity", "a2"), 1) << report_summary(report);
  EXPECT_EQ(count(report, "grasp-point", "a1"), 1) << report_summary(report);
}

TEST(VerifierCooperative, HolderLeftBehind) {
  Fault fault;
  fault.a2_left_behind = true;
  const Report report = check(cooperative_run(fault), false);
  EXPECT_EQ(report.verdict, Verdict::kFail);
  bool column = false;
  for (const Violation& v : report.violations)
    if (v.clause == "discrete" && v.round == 1 && v.detail.find("a2: grasp column is none") != std::string::npos) column = true;
  EXPECT_TRUE(column) << report_summary(report);
  EXPECT_GE(count(report, "end", "a2"), 1) << report_summary(report);
  EXPECT_EQ(count(report, "end", "a1"), 0) << report_summary(report);
}

TEST(VerifierCooperative, GroupEndingOutsideTheRegion) {
  Fault fault;
  fault.transport_share = 0.7;  // 2.4 m short of bay_b's centre
  const Report report = check(cooperative_run(fault), false);
  EXPECT_EQ(report.verdict, Verdict::kFail);
  for (const char* body : {"a1", "a2", "bar"}) {
    const int entries = static_cast<int>(std::count_if(report.violations.begin(), report.violations.end(), [&](const Violation& v) {
      return v.clause == "end" && v.round == 1 && names(v, body);
    }));
    EXPECT_GE(entries, 1) << body << "\n" << report_summary(report);
  }
  // The bar's end entries: one per ellipsoid, one occurrence each (the group's object counted once),
  // carried by the whole group.
  for (const Violation& v : report.violations)
    if (v.clause == "end" && names(v, "bar")) {
      EXPECT_EQ(v.occurrences, 1);
      EXPECT_EQ(v.bodies[0].carried_by, "a1, a2");
    }
}

// Def. 7 extended: an object is held by at most its carriers; a one-carrier object by one agent.
TEST(VerifierCooperative, TooManyHoldersAreRejected) {
  const Scenario s = scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/coop_transport.yaml");
  const int bar = s.object_index("bar"), box = s.object_index("box");
  scenario::Round idle;
  for (std::size_t i = 0; i < s.agents.size(); ++i)
    idle.push_back(testing::action(ActionType::kIdle, static_cast<int>(i), s.agents[i].start_region, s.agents[i].start_region));
  auto details = [&](const std::vector<int>& grasp) {
    Trajectory trajectory;
    for (double t : {0.0, 0.01}) {
      TrajectorySample sample;
      sample.t = t;
      for (std::size_t i = 0; i < s.agents.size(); ++i) {
        sample.q.push_back(s.initial_configuration(static_cast<int>(i)));
        sample.qd.push_back(Eigen::VectorXd::Zero(3));
        sample.grasp.push_back(grasp[i]);
      }
      for (std::size_t j = 0; j < s.objects.size(); ++j) sample.object_pose.push_back(s.initial_object_pose(static_cast<int>(j)));
      trajectory.samples.push_back(sample);
    }
    Options options;
    std::string text;
    for (const Violation& v : verify(s, trajectory, {idle}, options).violations) text += v.detail + "\n";
    return text;
  };
  EXPECT_NE(details({bar, bar, bar}).find("object bar is held by 3 agents, it takes 2 carriers"), std::string::npos);
  EXPECT_EQ(details({bar, bar, -1}).find("held by"), std::string::npos);
  EXPECT_NE(details({box, -1, box}).find("object box is held by both a1 and a3"), std::string::npos);
}

}  // namespace
}  // namespace ferry::verify
