#pragma once
// The planted-fault suite (docs/verification.md §8): faults planted into copies of trajectories that
// Ferry's simulator produced for the bundled scenarios, each with the verdict, clause, bodies and time
// window the verifier must report. planted_test simulates the clean trajectories (navfn::run_rounds at
// 2 ms sampling), plants each fault into a copy and verifies it in-process.
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "scenario/trajectory.h"

namespace ferry::verify::planted {

/// What the verifier must say about a planted fault, in one mode.
struct Expectation {
  bool strict = false;
  /// "fail" (a violation), "unproven" (an unproven entry, no violation needed), "not pass" (either), or
  /// "input" (the trajectory is rejected as bad input).
  std::string outcome;
  std::string clause;               ///< the entry's clause ("" for input errors)
  std::vector<std::string> bodies;  ///< names the entry must mention
  double t_first = 0, t_last = 0;   ///< s: the entry must overlap [t_first, t_last]
};

struct Fault {
  std::string name;
  std::string scenario;  ///< "transitions" (Fig. 2) or "ltl" (the swap round of Figs. 3–4)
  std::string what;      ///< one line for the docs
  /// Plants the fault into a copy of the clean trajectory; returns the expectations.
  std::function<std::vector<Expectation>(const scenario::Scenario&, scenario::Trajectory&)> plant;
};

namespace detail {

inline double duration(const scenario::Trajectory& t) { return t.samples.back().t - t.samples.front().t; }

// Applies `change` to every sample with t in [t0, t1].
inline void over(scenario::Trajectory& t, double t0, double t1, const std::function<void(scenario::TrajectorySample&)>& change) {
  for (scenario::TrajectorySample& sample : t.samples)
    if (sample.t >= t0 - 1e-9 && sample.t <= t1 + 1e-9) change(sample);
}

// Index of the first sample at or after t.
inline std::size_t at(const scenario::Trajectory& t, double time) {
  std::size_t k = 0;
  while (k + 1 < t.samples.size() && t.samples[k].t < time - 1e-9) ++k;
  return k;
}

inline double period(const scenario::Trajectory& t) { return t.samples[1].t - t.samples[0].t; }

}  // namespace detail

/// The fault table. Times are fractions of the clean trajectory's duration T, so that the suite does
/// not depend on how long the simulated round took.
inline std::vector<Fault> faults() {
  using detail::at;
  using detail::duration;
  using detail::over;
  using detail::period;
  using scenario::Scenario;
  using scenario::Trajectory;
  using scenario::TrajectorySample;
  std::vector<Fault> list;

  list.push_back({"teleport_into_region", "transitions",
                  "a3 (going pi3 -> pi4) sits wholly inside pi1 for 1 s, never touching its boundary at a sample",
                  [](const Scenario& s, Trajectory& t) {
                    const double t0 = 0.3 * duration(t), h = period(t);
                    const Eigen::VectorXd q = s.agents[2].parking_configuration(s.regions[s.region_index("pi1")]);
                    over(t, t0, t0 + 1, [&](TrajectorySample& x) { x.q[2] = q, x.qd[2].setZero(); });
                    return std::vector<Expectation>{{false, "fail", "Def3", {"a3"}, t0 - h, t0 + 1 + h},
                                                    {true, "fail", "Def3", {"a3"}, t0 - h, t0 + 1 + h}};
                  }});

  list.push_back({"pass_through_between_samples", "transitions",
                  "between two samples a3 jumps from 1.3 m left of pi1's centre to 1.3 m right of it: outside at both",
                  [](const Scenario& s, Trajectory& t) {
                    const std::size_t k = at(t, 0.4 * duration(t));
                    const Eigen::Vector3d c = s.regions[s.region_index("pi1")].ball.center;
                    for (std::size_t m : {k, k + 1}) {
                      t.samples[m].q[2][0] = c.x() + (m == k ? -1.3 : 1.3) - 0.17;
                      t.samples[m].q[2][1] = c.y();
                    }
                    return std::vector<Expectation>{{true, "not pass", "", {"a3"}, t.samples[k].t, t.samples[k + 1].t}};
                  }});

  list.push_back({"time_gap", "transitions", "0.5 s of samples are missing while everybody moves",
                  [](const Scenario&, Trajectory& t) {
                    const double t0 = 0.5 * duration(t);
                    std::vector<TrajectorySample> kept;
                    for (const TrajectorySample& x : t.samples)
                      if (x.t <= t0 + 1e-9 || x.t >= t0 + 0.5 - 1e-9) kept.push_back(x);
                    t.samples = kept;
                    return std::vector<Expectation>{{true, "unproven", "acceleration-bound", {}, t0, t0 + 0.5}};
                  }});

  list.push_back({"repeated_time", "transitions", "one sample repeats the previous sample's time with a new state",
                  [](const Scenario&, Trajectory& t) {
                    const std::size_t k = at(t, 0.55 * duration(t));
                    t.samples[k].t = t.samples[k - 1].t;
                    return std::vector<Expectation>{{false, "fail", "discrete", {}, t.samples[k].t, t.samples[k].t}};
                  }});

  list.push_back({"joint_beyond_limit", "transitions", "a2's arm angle theta is 2.1 rad (URDF upper limit 1.9) for 0.5 s",
                  [](const Scenario&, Trajectory& t) {
                    const double t0 = 0.2 * duration(t);
                    over(t, t0, t0 + 0.5, [](TrajectorySample& x) { x.q[1][2] = 2.1; });
                    return std::vector<Expectation>{{false, "fail", "joint-limit", {"a2"}, t0, t0 + 0.5},
                                                    {true, "fail", "joint-limit", {"a2"}, t0, t0 + 0.5}};
                  }});

  list.push_back({"arm_folded_onto_base", "transitions", "a3's arm folded back onto its own base (theta = 2.9 rad) for 0.5 s",
                  [](const Scenario&, Trajectory& t) {
                    const double t0 = 0.6 * duration(t);
                    over(t, t0, t0 + 0.5, [](TrajectorySample& x) { x.q[2][2] = 2.9; });
                    return std::vector<Expectation>{{false, "fail", "self-contact", {"a3"}, t0, t0 + 0.5}};
                  }});

  list.push_back({"held_object_drifts", "transitions", "o1, held by a1, slides 1 mm per second away from a1's end-effector",
                  [](const Scenario&, Trajectory& t) {
                    const double t0 = 0.35 * duration(t);
                    over(t, t0, duration(t), [&](TrajectorySample& x) {
                      x.object_pose[0].translation().z() += 1e-3 * (x.t - t0);
                    });
                    return std::vector<Expectation>{{false, "fail", "grasp-rigidity", {"a1", "o1"}, t0 + 0.01, t0 + 0.02}};
                  }});

  list.push_back({"object_dropped", "transitions", "a1's grasp column is empty from 0.7 T on; o1 stays where it was",
                  [](const Scenario&, Trajectory& t) {
                    const double t0 = 0.7 * duration(t);
                    const geometry::Pose X = t.samples[at(t, t0)].object_pose[0];
                    over(t, t0, duration(t), [&](TrajectorySample& x) { x.grasp[0] = -1, x.object_pose[0] = X; });
                    return std::vector<Expectation>{{false, "fail", "discrete", {}, t0, t0 + 0.01},
                                                    {true, "fail", "discrete", {}, t0, t0 + 0.01}};
                  }});

  list.push_back({"phi_V_missing", "transitions", "the phi and V columns are empty for 1 s",
                  [](const Scenario&, Trajectory& t) {
                    const double t0 = 0.45 * duration(t);
                    over(t, t0, t0 + 1, [](TrajectorySample& x) { x.phi = x.V = std::nan(""); });
                    return std::vector<Expectation>{{true, "unproven", "lyapunov", {}, t0, t0 + 1}};
                  }});

  list.push_back({"V_increases", "transitions", "V (and phi with it, so that V = Phi0 phi + KE still holds) rises by 1 J",
                  [](const Scenario& s, Trajectory& t) {
                    const double t0 = 0.25 * duration(t);
                    const double potential_scale = s.control.k * s.workspace.radius;
                    over(t, t0, t0 + 0.2, [&](TrajectorySample& x) { x.V += 1.0, x.phi += 1.0 / potential_scale; });
                    return std::vector<Expectation>{{false, "fail", "lyapunov", {}, t0, t0 + 0.2}};
                  }});

  list.push_back({"V_not_the_energy", "transitions", "the recorded V is 0.01 J below Phi0 phi + KE at one sample",
                  [](const Scenario&, Trajectory& t) {
                    const std::size_t k = at(t, 0.65 * duration(t));
                    t.samples[k].V -= 0.01;
                    return std::vector<Expectation>{{false, "fail", "lyapunov", {}, t.samples[k].t, t.samples[k].t}};
                  }});

  list.push_back({"agents_collide", "transitions", "a2's base is put on a1's for 0.3 s",
                  [](const Scenario&, Trajectory& t) {
                    const double t0 = 0.15 * duration(t);
                    over(t, t0, t0 + 0.3, [](TrajectorySample& x) {
                      x.q[1][0] = x.q[0][0] + 0.3, x.q[1][1] = x.q[0][1];
                    });
                    return std::vector<Expectation>{{false, "fail", "Def5(ii)", {"a1", "a2"}, t0, t0 + 0.3}};
                  }});

  list.push_back({"leaves_workspace", "transitions", "a3's base is at 9.9 m from the workspace centre (r0 = 10 m) for 0.3 s",
                  [](const Scenario&, Trajectory& t) {
                    const double t0 = 0.75 * duration(t);
                    over(t, t0, t0 + 0.3, [](TrajectorySample& x) { x.q[2][0] = 9.9, x.q[2][1] = 0; });
                    return std::vector<Expectation>{{false, "fail", "workspace", {"a3"}, t0, t0 + 0.3}};
                  }});

  list.push_back({"sidecar_actions_differ", "transitions", "the sidecar says a3 went to pi1, the plan says pi4",
                  [](const Scenario& s, Trajectory& t) {
                    t.rounds.at(0).actions[2].to = s.region_index("pi1");
                    return std::vector<Expectation>{{false, "fail", "discrete", {}, 0, duration(t)}};
                  }});

  list.push_back({"sidecar_of_another_scenario", "transitions",
                  "the sidecar's effort limits name the two agents of the LTL scenario",
                  [](const Scenario&, Trajectory& t) {
                    t.effort_limits.pop_back();
                    return std::vector<Expectation>{{false, "input", "", {}, 0, 0}};
                  }});

  list.push_back({"resting_object_moves", "ltl", "o1, resting in pi1 with nobody holding it, slides 2 cm during the swap",
                  [](const Scenario&, Trajectory& t) {
                    const double t0 = 0.5 * duration(t);
                    over(t, t0, t0 + 0.2, [&](TrajectorySample& x) { x.object_pose[0].translation().y() += 0.1 * (x.t - t0); });
                    over(t, t0 + 0.2 + 1e-6, duration(t), [&](TrajectorySample& x) { x.object_pose[0].translation().y() += 0.02; });
                    return std::vector<Expectation>{{true, "unproven", "free-object", {"o1"}, t0, t0 + 0.2}};
                  }});

  return list;
}

}  // namespace ferry::verify::planted
