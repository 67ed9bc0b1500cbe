// Planted faults on hand-built trajectories over the bundled scenarios: each must be caught with the
// right clause at the right time, and the clean trajectories must pass in both modes.
#include "verify/verifier.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>

#include "common/errors.h"
#include "geometry/region_queries.h"
#include "synthetic_trajectory.h"

namespace ferry::verify {
namespace {

using scenario::ActionType;
using scenario::Scenario;
using scenario::Trajectory;
using testing::AgentMotion;
using testing::SyntheticRound;

const Scenario& transitions() {
  static const Scenario s = scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_transitions.yaml");
  return s;
}
const Scenario& ltl() {
  static const Scenario s = scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_ltl.yaml");
  return s;
}

int region(const Scenario& s, const char* name) { return s.region_index(name); }

// The synthetic paths are minimum-jerk curves over ≥ 2 s; their accelerations stay below
// 5.78 L/T² ≈ 1 m/s² for the slowest and ≈ 10.4 m/s² for the 2 s swap, so these bounds hold.
constexpr double kSlowAcceleration = 2.0;
constexpr double kFastAcceleration = 15.0;

Report run(const Scenario& s, const Trajectory& trajectory, const std::vector<scenario::Round>& rounds, bool strict,
           double acceleration = kSlowAcceleration) {
  Options options;
  options.strict = strict;
  options.max_joint_acceleration = acceleration;
  return verify(s, trajectory, rounds, options);
}

bool involves(const Violation& v, const std::string& name) {
  for (const BodyPart& p : v.bodies)
    if (p.name == name) return true;
  return false;
}

// The violation with this clause naming all `names`, whose time span contains t (± slack s).
const Violation* find(const Report& report, const std::string& clause, const std::vector<std::string>& names, double t,
                      double slack = 1e-9) {
  for (const Violation& v : report.violations) {
    if (v.clause != clause || v.t_first > t + slack || v.t_last < t - slack) continue;
    if (std::all_of(names.begin(), names.end(), [&](const std::string& n) { return involves(v, n); })) return &v;
  }
  return nullptr;
}

// Sec. 5, Fig. 2: a1 transports o1 pi1 → pi2, a2 goes pi2 → pi1 (both over 20 s, bulging to their
// left so that they pass each other 2 m apart), a3 goes pi3 → pi4 over the first 10 s.
SyntheticRound transitions_round(double bulge_a1 = 1.0, double bulge_a2 = 1.0) {
  const Scenario& s = transitions();
  SyntheticRound round;
  const auto& pi = s.regions;
  round.motions = {
      {s.initial_configuration(0), s.agents[0].carrying_configuration(pi[region(s, "pi2")]), 0, 20, bulge_a1},
      {s.initial_configuration(1), s.agents[1].parking_configuration(pi[region(s, "pi1")]), 0, 20, bulge_a2},
      {s.initial_configuration(2), s.agents[2].parking_configuration(pi[region(s, "pi4")]), 0, 10, 0.0},
  };
  return round;
}

std::string why(const Report& report) { return report_summary(report); }

// When `clause` is violated in a dense recording: [first, last] over its violations (first > last
// if never).
struct Window {
  double first = 1e9, last = -1e9;
};
Window violation_window(const Report& report, const std::string& clause) {
  Window w;
  for (const Violation& v : report.violations)
    if (v.clause == clause) w.first = std::min(w.first, v.t_first), w.last = std::max(w.last, v.t_last);
  return w;
}

// Sample times every `dt` over [0, duration] except those within `margin` of the window.
std::vector<double> times_outside(double duration, double dt, const Window& w, double margin) {
  std::vector<double> times;
  for (double t : testing::uniform_times(0, duration, dt))
    if (t < w.first - margin || t > w.last + margin) times.push_back(t);
  return times;
}

TEST(VerifierTransitions, CleanTrajectoryPassesInBothModes) {
  const Scenario& s = transitions();
  Trajectory trajectory = testing::make_trajectory(s, transitions_round(), testing::uniform_times(0, 20, 0.01));
  testing::fill_lyapunov_columns(s, s.rounds[0], trajectory);
  const Report sample = run(s, trajectory, s.rounds, false);
  EXPECT_TRUE(sample.pass) << why(sample);
  EXPECT_EQ(sample.mode, Mode::kSample);
  ASSERT_EQ(sample.rounds.size(), 1u);
  // The two crossing agents pass 2 m apart (bulges of 1 m each) minus their reach: well above 1 m.
  EXPECT_GT(sample.rounds[0].min_clearance.agent_agent, 1.0);
  EXPECT_GT(sample.rounds[0].min_clearance.region_boundary, 0.0);
  EXPECT_GT(sample.rounds[0].min_clearance.workspace, 0.0);
  EXPECT_EQ(sample.rounds[0].lyapunov, "checked (2001 samples)");
  const Report strict = run(s, trajectory, s.rounds, true);
  EXPECT_TRUE(strict.pass) << why(strict);
  EXPECT_EQ(strict.mode, Mode::kStrict);
  EXPECT_EQ(strict.rounds[0].intervals_failed, 0);
  EXPECT_EQ(strict.rounds[0].intervals_direct + strict.rounds[0].intervals_bisected, 2000);
}

TEST(VerifierTransitions, AgentsDrivenThroughEachOther) {
  const Scenario& s = transitions();
  // Straight paths: a1 and a2 meet head-on at the middle, t = 10 s.
  const Trajectory trajectory = testing::make_trajectory(s, transitions_round(0.0, 0.0), testing::uniform_times(0, 20, 0.01));
  const Report report = run(s, trajectory, s.rounds, false);
  EXPECT_FALSE(report.pass);
  const Violation* v = find(report, "Def5(ii)", {"a1", "a2"}, 10.0);
  ASSERT_NE(v, nullptr) << why(report);
  EXPECT_LT(v->value, 0.0);  // overlapping: a penetration depth
  EXPECT_GT(v->occurrences, 1);  // consecutive samples grouped into one entry
  EXPECT_EQ(v->round, 0);
  // One entry per ellipsoid pair, not per sample.
  int entries = 0;
  for (const Violation& w : report.violations)
    if (w.clause == v->clause && w.bodies[0].link == v->bodies[0].link && w.bodies[0].ellipsoid == v->bodies[0].ellipsoid &&
        w.bodies[1].link == v->bodies[1].link && w.bodies[1].ellipsoid == v->bodies[1].ellipsoid && involves(w, "a1") &&
        involves(w, "a2"))
      ++entries;
  EXPECT_EQ(entries, 1);
  EXPECT_FALSE(report.rounds[0].pass);
}

TEST(VerifierTransitions, AgentClippingANonGoalRegion) {
  const Scenario& s = transitions();
  // a2 swings 6.3 m to the upper left: its middle passes ~1.1 m from the centre of pi4 (r = 1 m),
  // so its 0.26 m base sphere crosses ∂pi4 around t = 10 s.
  const Trajectory trajectory = testing::make_trajectory(s, transitions_round(1.0, -6.3), testing::uniform_times(0, 20, 0.01));
  const Report report = run(s, trajectory, s.rounds, false);
  const Violation* v = find(report, "Def3", {"a2"}, 10.0, 0.5);
  ASSERT_NE(v, nullptr) << why(report);
  EXPECT_EQ(v->region, "pi4");
  EXPECT_LT(v->value, 0.0);
  for (const Violation& w : report.violations) EXPECT_TRUE(involves(w, "a2")) << why(report);
}

TEST(VerifierTransitions, TeleportIntoAForbiddenRegionIsCaughtByContinuity) {
  const Scenario& s = transitions();
  Trajectory trajectory = testing::make_trajectory(s, transitions_round(), testing::uniform_times(0, 20, 0.01));
  // a3 (going pi3 -> pi4) sits wholly inside pi1 for t in [5, 6] s: it never touches ∂pi1 at a sample,
  // yet it was outside at t = 4.99 s and inside at t = 5 s.
  const Eigen::VectorXd q_in_pi1 = s.agents[2].parking_configuration(s.regions[region(s, "pi1")]);
  for (auto& sample : trajectory.samples)
    if (sample.t >= 5.0 - 1e-9 && sample.t <= 6.0 + 1e-9) sample.q[2] = q_in_pi1, sample.qd[2].setZero();
  for (bool strict : {false, true}) {
    const Report report = run(s, trajectory, s.rounds, strict);
    const Violation* v = nullptr;
    for (const Violation& w : report.violations)
      if (w.clause == "Def3" && w.region == "pi1" && involves(w, "a3") && !w.between_samples) v = &w;
    ASSERT_NE(v, nullptr) << why(report);
    EXPECT_NEAR(v->t_first, 4.99, 1e-9);  // the interval [t_k, t_k+1] of the entry
    EXPECT_NEAR(v->t_last, 6.01, 1e-9);   // ... and of the exit
    EXPECT_LT(v->value, 0.0);
  }
}

TEST(VerifierTransitions, JointBeyondItsLimitAndFoldedArmTouchingItsBase) {
  const Scenario& s = transitions();
  Trajectory trajectory = testing::make_trajectory(s, transitions_round(), testing::uniform_times(0, 20, 0.01));
  const Report clean = run(s, trajectory, s.rounds, false);
  ASSERT_TRUE(clean.pass) << why(clean);
  EXPECT_GT(clean.rounds[0].min_clearance.self_contact, 0.0);
  EXPECT_GE(clean.rounds[0].min_clearance.joint_limit, 0.0);
  // a3 raises its arm to θ = 2.0 rad (URDF upper limit 1.9) for t in [3, 4] s, then folds it back onto
  // its base (θ = 2.9 rad) for t in [7, 8] s.
  for (auto& sample : trajectory.samples) {
    if (sample.t >= 3.0 - 1e-9 && sample.t <= 4.0 + 1e-9) sample.q[2][2] = 2.0;
    if (sample.t >= 7.0 - 1e-9 && sample.t <= 8.0 + 1e-9) sample.q[2][2] = 2.9;
  }
  const Report report = run(s, trajectory, s.rounds, false);
  const Violation* limit = find(report, "joint-limit", {"a3"}, 3.5);
  ASSERT_NE(limit, nullptr) << why(report);
  EXPECT_NEAR(limit->t_first, 3.0, 1e-9);
  EXPECT_NEAR(limit->t_last, 4.0, 1e-9);
  EXPECT_NEAR(limit->value, 1.9 - 2.0, 1e-12);
  EXPECT_EQ(limit->bodies[0].joint, "theta");
  EXPECT_EQ(find(report, "self-contact", {"a3"}, 3.5), nullptr) << why(report);  // 2.0 rad: not yet folded
  const Violation* fold = find(report, "self-contact", {"a3"}, 7.5);
  ASSERT_NE(fold, nullptr) << why(report);
  ASSERT_EQ(fold->bodies.size(), 2u);
  EXPECT_EQ(fold->bodies[0].link, "base");
  EXPECT_EQ(fold->bodies[1].link, "arm");
  EXPECT_NEAR(fold->t_first, 7.0, 1e-9);
  EXPECT_NEAR(fold->t_last, 8.0, 1e-9);
}

TEST(VerifierTransitions, CarriedObjectPressedIntoItsCarriersBase) {
  const Scenario& s = transitions();
  SyntheticRound round = transitions_round();
  Trajectory trajectory = testing::make_trajectory(s, round, testing::uniform_times(0, 20, 0.01));
  // For t in [12, 13] s the recorded pose of o1 (held by a1) sits on a1's base, 0.2 m above its centre.
  for (auto& sample : trajectory.samples) {
    if (sample.t < 12.0 - 1e-9 || sample.t > 13.0 + 1e-9) continue;
    geometry::Pose X = geometry::Pose::Identity();
    X.translation() = geometry::Vec3(sample.q[0][0], sample.q[0][1], 0.35);
    sample.object_pose[0] = X;
  }
  const Report report = run(s, trajectory, s.rounds, false);
  const Violation* v = find(report, "self-contact", {"a1", "o1"}, 12.5);
  ASSERT_NE(v, nullptr) << why(report);
  EXPECT_EQ(v->bodies[0].link, "base");
  EXPECT_EQ(v->bodies[1].carried_by, "a1");
}

TEST(VerifierTransitions, ObjectDroppedOutsideTheGoalRegion) {
  const Scenario& s = transitions();
  SyntheticRound round = transitions_round();
  // a1 lets go of o1 at t = 15 s, 1.5 m before pi2; o1 stays where it was released.
  const Trajectory reference = testing::make_trajectory(s, round, {15.0});
  const geometry::Pose X_drop = reference.samples[0].object_pose[0];
  round.grasp = [](double t, int agent) { return agent == 0 && t < 15.0 ? 0 : -1; };
  round.free_object_pose = [X_drop](double, int) { return X_drop; };
  const Trajectory trajectory = testing::make_trajectory(s, round, testing::uniform_times(0, 20, 0.01));
  const Report report = run(s, trajectory, s.rounds, false);
  const Violation* v = find(report, "end", {"o1"}, 20.0);
  ASSERT_NE(v, nullptr) << why(report);
  EXPECT_EQ(v->region, "pi2");
  EXPECT_LT(v->value, s.simulation.epsilon);
  // The grasp column went empty in a transport round.
  EXPECT_NE(find(report, "discrete", {}, 15.0), nullptr) << why(report);
}

TEST(VerifierTransitions, RoundEndingOutsideItsGoal) {
  const Scenario& s = transitions();
  SyntheticRound round = transitions_round();
  // a3 stops at 85 % of the way to pi4, 2 m from its centre.
  AgentMotion& a3 = round.motions[2];
  a3.q_end = a3.q_start + 0.85 * (a3.q_end - a3.q_start);
  const Trajectory trajectory = testing::make_trajectory(s, round, testing::uniform_times(0, 20, 0.01));
  const Report report = run(s, trajectory, s.rounds, false);
  const Violation* v = find(report, "end", {"a3"}, 20.0);
  ASSERT_NE(v, nullptr) << why(report);
  EXPECT_EQ(v->region, "pi4");
  for (const Violation& w : report.violations) EXPECT_EQ(w.clause, "end") << why(report);
}

// Sec. 5, Figs. 3–4: the swap a1 pi1 → pi2 ∥ a2 pi2 → pi1 (the object o1 rests in pi1).
std::vector<scenario::Round> swap_rounds() {
  const Scenario& s = ltl();
  const int pi1 = region(s, "pi1"), pi2 = region(s, "pi2");
  return {{testing::action(ActionType::kGoto, 0, pi1, pi2), testing::action(ActionType::kGoto, 1, pi2, pi1)}};
}

// Both agents bulge to the upper left of the straight line (a1 by bulge_a1, a2 by −bulge_a2), so that
// a2 enters pi1 from above instead of sweeping over o1, which rests 0.35 m in front (+x) of its spot.
SyntheticRound swap_round(double duration, double bulge_a1, double bulge_a2) {
  const Scenario& s = ltl();
  SyntheticRound round;
  round.motions = {
      {s.initial_configuration(0), s.agents[0].parking_configuration(s.regions[region(s, "pi2")]), 0, duration, bulge_a1},
      {s.initial_configuration(1), s.agents[1].parking_configuration(s.regions[region(s, "pi1")]), 0, duration, bulge_a2},
  };
  return round;
}

TEST(VerifierLtl, CleanSwapPassesInBothModes) {
  const Scenario& s = ltl();
  Trajectory trajectory = testing::make_trajectory(s, swap_round(20, 2.5, -1.0), testing::uniform_times(0, 20, 0.01));
  testing::fill_lyapunov_columns(s, swap_rounds()[0], trajectory);
  const Report sample = run(s, trajectory, swap_rounds(), false);
  EXPECT_TRUE(sample.pass) << why(sample);
  const Report strict = run(s, trajectory, swap_rounds(), true);
  EXPECT_TRUE(strict.pass) << why(strict);
}

TEST(VerifierLtl, AgentLeavingTheWorkspace) {
  const Scenario& s = ltl();
  // a1 swings 6 m to its left: its middle is 6.14 m from p_0, beyond r_0 = 6 m.
  const Trajectory trajectory = testing::make_trajectory(s, swap_round(20, 6.0, -1.0), testing::uniform_times(0, 20, 0.01));
  const Report report = run(s, trajectory, swap_rounds(), false);
  const Violation* v = find(report, "workspace", {"a1"}, 10.0);
  ASSERT_NE(v, nullptr) << why(report);
  EXPECT_EQ(v->region, "workspace");
  EXPECT_LT(v->value, 0.0);
  for (const Violation& w : report.violations) EXPECT_EQ(w.clause, "workspace") << why(report);
}

// a1 lowers its arm onto o1 over [0, 2] s; a2 stays parked in pi2.
SyntheticRound grasp_round() {
  const Scenario& s = ltl();
  SyntheticRound round;
  const scenario::Region& pi1 = s.regions[region(s, "pi1")];
  round.motions = {{s.initial_configuration(0), s.agents[0].carrying_configuration(pi1), 0, 2, 0},
                   {s.initial_configuration(1), s.initial_configuration(1), 0, 2, 0}};
  return round;
}

std::vector<scenario::Round> grasp_rounds() {
  const Scenario& s = ltl();
  const int pi1 = region(s, "pi1"), pi2 = region(s, "pi2");
  return {{testing::action(ActionType::kGrasp, 0, pi1, pi1, 0), testing::action(ActionType::kIdle, 1, pi2, pi2)}};
}

TEST(VerifierLtl, CleanGraspPassesInBothModes) {
  const Scenario& s = ltl();
  SyntheticRound round = grasp_round();
  round.grasp = [](double t, int agent) { return agent == 0 && t >= 2.0 ? 0 : -1; };
  const Trajectory trajectory = testing::make_trajectory(s, round, testing::uniform_times(0, 3, 0.01));
  const Report sample = run(s, trajectory, grasp_rounds(), false);
  EXPECT_TRUE(sample.pass) << why(sample);
  const Report strict = run(s, trajectory, grasp_rounds(), true);
  EXPECT_TRUE(strict.pass) << why(strict);
}

TEST(VerifierLtl, GraspOfADistantObject) {
  const Scenario& s = ltl();
  SyntheticRound round = grasp_round();
  // The recorded grasp is a2's, from pi2, of o1 resting in pi1, from t = 1 s on.
  round.grasp = [](double t, int agent) { return agent == 1 && t >= 1.0 ? 0 : -1; };
  round.objects_follow_carrier = false;  // o1 stays where it rests
  const Trajectory trajectory = testing::make_trajectory(s, round, testing::uniform_times(0, 3, 0.01));
  const Report report = run(s, trajectory, grasp_rounds(), false);
  const Violation* v = find(report, "grasp", {"o1"}, 1.0);
  ASSERT_NE(v, nullptr) << why(report);
  EXPECT_DOUBLE_EQ(v->t_first, 1.0);
  EXPECT_EQ(v->region, "pi2");
  EXPECT_NE(find(report, "discrete", {}, 1.0), nullptr) << why(report);
}

TEST(VerifierLtl, ContactOnlyBetweenSamplesIsCaughtByStrictModeOnly) {
  const Scenario& s = ltl();
  // A fast head-on swap (2 s): find the contact window on a dense (1 kHz) recording...
  const SyntheticRound round = swap_round(2, 0.0, 0.0);
  const Report dense = run(s, testing::make_trajectory(s, round, testing::uniform_times(0, 2, 0.001)), swap_rounds(), false);
  const Window contact = violation_window(dense, "Def3");
  const double t_first = contact.first, t_last = contact.last;
  ASSERT_LT(t_first, t_last) << why(dense);
  // ... then record every 10 ms except inside that window (plus one dense step either side).
  const Trajectory sparse = testing::make_trajectory(s, round, times_outside(2, 0.01, contact, 0.001));
  const Report sample = run(s, sparse, swap_rounds(), false, kFastAcceleration);
  EXPECT_TRUE(sample.pass) << why(sample);
  const Report strict = run(s, sparse, swap_rounds(), true, kFastAcceleration);
  EXPECT_FALSE(strict.pass);
  bool caught = false;
  for (const Violation& v : strict.violations)
    caught = caught || (v.between_samples && v.clause == "Def3" && involves(v, "a1") && involves(v, "a2") &&
                        v.t_first > t_first - 0.011 && v.t_last < t_last + 0.011);
  EXPECT_TRUE(caught) << why(strict);
  EXPECT_GT(strict.rounds[0].intervals_failed, 0);
}

TEST(VerifierLtl, StrictModeIsSoundWhenTheInterpolationMissesTheFault) {
  const Scenario& s = ltl();
  // a1 swings out to 6.04 m from p_0: its base (r = 0.26 m) leaves the workspace (r_0 = 6 m) on the
  // true, curved path. Dropping every sample of that stretch leaves a chord between two samples that
  // lies inside the (convex) workspace: sample mode and the interpolation alone see nothing.
  const SyntheticRound round = swap_round(20, 5.9, -1.0);
  const Report dense = run(s, testing::make_trajectory(s, round, testing::uniform_times(0, 20, 0.01)), swap_rounds(), false);
  const Window outside = violation_window(dense, "workspace");
  const double t_first = outside.first, t_last = outside.last;
  ASSERT_LT(t_first, t_last) << why(dense);
  const Trajectory sparse = testing::make_trajectory(s, round, times_outside(20, 0.01, outside, 0.01));
  EXPECT_TRUE(run(s, sparse, swap_rounds(), false).pass);
  const Report strict = run(s, sparse, swap_rounds(), true);
  const Violation* v = find(strict, "workspace", {"a1"}, 0.5 * (t_first + t_last), 0.5 * (t_last - t_first));
  ASSERT_NE(v, nullptr) << why(strict);
  EXPECT_TRUE(v->between_samples);
}

TEST(VerifierReport, JsonReproducesTheViolation) {
  const Scenario& s = transitions();
  const Trajectory trajectory = testing::make_trajectory(s, transitions_round(1.0, -6.3), testing::uniform_times(0, 20, 0.01));
  const Report report = run(s, trajectory, s.rounds, false);
  const nlohmann::json j = nlohmann::json::parse(report_json(report));
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["mode"], "sample");
  ASSERT_FALSE(j["violations"].empty());
  const nlohmann::json& v = j["violations"][0];
  EXPECT_EQ(v["clause"], "Def3");
  ASSERT_EQ(v["bodies"].size(), 1u);
  const nlohmann::json& body = v["bodies"][0];
  // Re-pose the agent from the printed q: the same ellipsoid, and the same clearance to ∂pi4.
  Eigen::VectorXd q(body["q"].size());
  for (Eigen::Index k = 0; k < q.size(); ++k) q[k] = body["q"][k].get<double>();
  const geometry::KinematicChain& chain = *s.agents[s.agent_index(body["name"])].chain;
  const std::vector<geometry::Ellipsoid> posed = chain.posed_ellipsoids(chain.link_poses(q));
  const std::vector<geometry::EllipsoidId> ids = chain.ellipsoid_ids();
  bool found = false;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (chain.links()[ids[k].link].name != body["link"] || ids[k].index != body["ellipsoid"]) continue;
    found = true;
    for (int c = 0; c < 3; ++c) EXPECT_EQ(posed[k].center()[c], body["ellipsoid_W"]["center"][c].get<double>());
    EXPECT_EQ(geometry::sphere_clearance(posed[k], s.regions[s.region_index(v["region"])].ball), v["signed_distance"].get<double>());
  }
  EXPECT_TRUE(found);
  EXPECT_TRUE(j["rounds"][0]["min_clearance"]["agent_agent"].is_number());
  EXPECT_TRUE(j["rounds"][0]["min_clearance"]["object_object"].is_null());  // one object: no pair
}

TEST(VerifierLyapunov, PhiAndVAreChecked) {
  const Scenario& s = transitions();
  Trajectory trajectory = testing::make_trajectory(s, transitions_round(), testing::uniform_times(0, 20, 0.01));
  testing::fill_lyapunov_columns(s, s.rounds[0], trajectory);
  const Report clean = run(s, trajectory, s.rounds, true);
  EXPECT_TRUE(clean.pass) << why(clean);
  EXPECT_EQ(clean.rounds[0].lyapunov, "checked (2001 samples)");
  // t = 5 s: V and φ rise together (V − KE = Φ₀φ still holds, but V increases).
  Trajectory rising = trajectory;
  rising.samples[500].V += 0.1;
  rising.samples[500].phi += 0.1 / (s.control.k * s.workspace.radius);
  rising.samples[800].phi = 1.0;  // t = 8 s: φ reaches 1
  const Report bad = run(s, rising, s.rounds, false);
  const Violation* rise = find(bad, "lyapunov", {}, 5.0);
  ASSERT_NE(rise, nullptr) << why(bad);
  EXPECT_EQ(rise->quantity, "V decrease");
  EXPECT_EQ(rise->t_last, 5.0);
  EXPECT_NE(find(bad, "lyapunov", {}, 8.0), nullptr) << why(bad);
  // t = 12 s: the recorded V disagrees with Φ₀φ plus the kinetic energy recomputed from the URDF.
  Trajectory wrong_energy = trajectory;
  wrong_energy.samples[1200].V -= 1e-3;
  const Report mismatch = run(s, wrong_energy, s.rounds, false);
  const Violation* energy = find(mismatch, "lyapunov", {}, 12.0);
  ASSERT_NE(energy, nullptr) << why(mismatch);
  EXPECT_EQ(energy->quantity, "V mismatch");
}

TEST(VerifierLyapunov, MissingColumnsAreUnprovenInStrictMode) {
  const Scenario& s = transitions();
  Trajectory trajectory = testing::make_trajectory(s, transitions_round(), testing::uniform_times(0, 20, 0.01));
  testing::fill_lyapunov_columns(s, s.rounds[0], trajectory);
  for (auto& sample : trajectory.samples)
    if (sample.t >= 6.0 - 1e-9 && sample.t <= 7.0 + 1e-9) sample.phi = sample.V = std::nan("");
  const Report sample = run(s, trajectory, s.rounds, false);
  EXPECT_TRUE(sample.pass) << why(sample);  // sample mode states what it did not check
  EXPECT_NE(sample.rounds[0].lyapunov.find("not checked at 101 samples"), std::string::npos) << sample.rounds[0].lyapunov;
  const Report strict = run(s, trajectory, s.rounds, true);
  EXPECT_EQ(strict.verdict, Verdict::kUnproven) << why(strict);
  EXPECT_TRUE(strict.violations.empty()) << why(strict);
  ASSERT_EQ(strict.unproven.size(), 1u) << why(strict);
  EXPECT_EQ(strict.unproven[0].clause, "lyapunov");
  EXPECT_NEAR(strict.unproven[0].t_first, 6.0, 1e-9);
  EXPECT_NEAR(strict.unproven[0].t_last, 7.0, 1e-9);
}

TEST(VerifierDiscrete, RoundsMustMatchThePlanAndTheSidecar) {
  const Scenario& s = transitions();
  Trajectory trajectory = testing::make_trajectory(s, transitions_round(), testing::uniform_times(0, 20, 0.01));
  // The sidecar says a3 went to pi1 instead of pi4.
  scenario::RoundRecord record;
  record.index = 0;
  record.actions = s.rounds[0];
  record.actions[2].to = region(s, "pi1");
  record.status = RoundStatus::kReached;
  trajectory.rounds.push_back(record);
  const Report report = run(s, trajectory, s.rounds, false);
  EXPECT_FALSE(report.pass);
  ASSERT_EQ(report.violations.size(), 1u) << why(report);
  EXPECT_EQ(report.violations[0].clause, "discrete");
  // A plan with a second round the trajectory never executed.
  std::vector<scenario::Round> longer = s.rounds;
  scenario::Round idle;
  for (int i = 0; i < 3; ++i) {
    const int at = s.apply(s.initial_state(), s.rounds[0]).agent_region[i];
    idle.push_back(testing::action(ActionType::kIdle, i, at, at));
  }
  longer.push_back(idle);
  trajectory.rounds.clear();
  const Report missing = run(s, trajectory, longer, false);
  ASSERT_EQ(missing.violations.size(), 1u) << why(missing);
  EXPECT_EQ(missing.violations[0].clause, "discrete");
  EXPECT_EQ(missing.violations[0].round, 1);
}

TEST(VerifierInput, TrajectoriesThatDoNotFitTheScenarioAreRejected) {
  const Scenario& s = transitions();
  const Trajectory good = testing::make_trajectory(s, transitions_round(), testing::uniform_times(0, 1, 0.1));
  Trajectory wrong_size = good;
  wrong_size.samples[3].q[1].resize(2);
  EXPECT_THROW(run(s, wrong_size, s.rounds, false), InputError);
  Trajectory backwards = good;
  backwards.samples[4].t = backwards.samples[2].t;
  EXPECT_THROW(run(s, backwards, s.rounds, false), InputError);
  Trajectory nan = good;
  nan.samples[5].qd[0][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(run(s, nan, s.rounds, false), InputError);
  Trajectory jump = good;
  jump.samples[6].round = 2;
  EXPECT_THROW(run(s, jump, s.rounds, false), InputError);
  Trajectory bad_grasp = good;
  bad_grasp.samples[1].grasp[2] = 5;
  EXPECT_THROW(run(s, bad_grasp, s.rounds, false), InputError);
  EXPECT_THROW(run(s, Trajectory{}, s.rounds, false), InputError);
}

}  // namespace
}  // namespace ferry::verify
