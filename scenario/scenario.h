#pragma once
// The scenario: everything a user states about one experiment (docs/scenario.md documents the YAML
// field by field). Loading validates it completely: a Scenario that exists is consistent with the
// paper's assumptions (Sec. 3 partition conditions, Problem 1, Defs. 1–2 at the start, Assumption 1
// for the parking and carrying configurations).
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/discrete.h"
#include "geometry/ellipsoid.h"
#include "geometry/kinematic_chain.h"

namespace ferry::scenario {

struct Region {
  std::string name;
  geometry::Ball ball;  ///< π_k = B(p_πk, r_k) (m)
  /// The capacity rule: how many agents may stand in the region at once (Def. 7 (i) has 1).
  int capacity = 1;
};

/// Gains of the control law (6) and the navigation function (5).
struct ControlParams {
  double kappa = 7.0;  ///< κ of eq. (5)
  double k = 30.0;     ///< gain on ∇φ: τ = ḡ − k ∇φ − d q̇
  double d = 10.0;     ///< damping gain K_i = d·I (N·s/m or N·m·s/rad)
};

/// The sample period strict verification needs with the bundled agents' effort limits (s).
inline constexpr double kStrictSamplePeriod = 0.002;

struct SimulationParams {
  double dt = 0.001;             ///< fixed integration step (s)
  double max_round_time = 60.0;  ///< a round not finished by then ends as `timeout` (s)
  /// Trajectory output period (s), a whole multiple of dt. When a scenario does not give it, every
  /// step up to the strict verifier's 2 ms (kStrictSamplePeriod): sparser samples leave strict mode's
  /// intervals unproven (docs/verification.md, "Sampling").
  double sample_period = kStrictSamplePeriod;
  double epsilon = 0.01;         ///< the margin ε of Defs. 1–2 (m)
  std::uint64_t seed = 1;        ///< seed of every random choice of a run
};

struct Agent {
  std::string name;
  std::filesystem::path model;  ///< absolute path of the URDF
  std::shared_ptr<const geometry::KinematicChain> chain;
  int start_region = -1;
  std::vector<std::vector<std::string>> labels;  ///< L_i: services per region index
  std::string task;                              ///< LTL over this agent's services ("" = no task)
  int base_x = -1, base_y = -1;  ///< q indices of the prismatic base joints along world x and y
  /// q relative to a region centre (base joints offset by the centre's x, y) in which the agent is
  /// parked empty-handed, and in which it holds an object resting at that object's spot.
  Eigen::VectorXd park_offset, carry_offset;
  /// True when the scenario left `park` / `carry` out and they were derived (scenario/derived_configurations.h).
  bool park_derived = false, carry_derived = false;

  /// The parking configuration q_i^k of Assumption 1 in `region`.
  Eigen::VectorXd parking_configuration(const Region& region) const;
  /// The configuration holding an object at its rest spot in `region` (grasp/release pose).
  Eigen::VectorXd carrying_configuration(const Region& region) const;
};

struct Object {
  std::string name;
  std::filesystem::path model;  ///< absolute path of the URDF (one link)
  std::shared_ptr<const geometry::KinematicChain> chain;
  int start_region = -1;
  std::vector<std::vector<std::string>> labels;  ///< L_Oj: services per region index
  std::string task;
  /// Rest position of the object frame: (dx, dy) from the region centre, z absolute height (m).
  geometry::Vec3 spot = geometry::Vec3::Zero();
  bool spot_derived = false;  ///< the scenario left `spot` out and it was derived
  /// How many agents carry it together (cooperative transportation, beyond the paper): they grasp
  /// it in one round, transport it together and release it together. 1 is the paper's object.
  int carriers = 1;
  /// With carriers ≥ 2: X_OG, one grasp frame per carrier in the object frame (given, or derived
  /// from the object's box); empty for a single carrier, whose grasp is its `carry` configuration.
  std::vector<geometry::Pose> grasps;
  bool grasps_derived = false;

  /// The object's rest pose x_Oj^k of Assumption 1 in `region` (axis-aligned).
  geometry::Pose rest_pose(const Region& region) const;
};

// The discrete vocabulary of Def. 7 is common/discrete.h's, shared with the planner.
using ferry::Action;
using ferry::ActionType;
using ferry::DiscreteState;
using ferry::Round;
using ferry::action_name;

/// The most regions a scenario may have: the transition system of Def. 7 keeps the regions in use as
/// one bit each of a 32-bit word (ltl/planning/transition_system.h). Checked before any other work, so that a
/// hostile count costs nothing; agents and objects are at most one per region, so at most this too.
inline constexpr int kMaxRegions = 32;

struct Scenario {
  std::string name;
  std::filesystem::path source;  ///< absolute path of the YAML file
  geometry::Ball workspace;      ///< W = B(p_0, r_0)
  std::vector<Region> regions;
  std::vector<Agent> agents;
  std::vector<Object> objects;
  std::vector<int> initial_grasp;  ///< per agent: object index or -1
  std::vector<Round> rounds;       ///< explicit rounds; empty when the LTL tasks drive the run
  ControlParams control;
  SimulationParams simulation;
  /// grasp_transform[i][j] = X_EO: object j's frame in agent i's end-effector frame while held.
  std::vector<std::vector<geometry::Pose>> grasp_transform;

  int region_index(const std::string& name) const;  ///< -1 if absent
  int agent_index(const std::string& name) const;
  int object_index(const std::string& name) const;

  DiscreteState initial_state() const;
  /// q_i(0): carrying configuration if agent i starts holding an object, else parking.
  Eigen::VectorXd initial_configuration(int agent) const;
  /// x_Oj(0): the rest pose in its start region.
  geometry::Pose initial_object_pose(int object) const;
  /// The discrete state after `round` from `state` (ferry::apply_round).
  DiscreteState apply(const DiscreteState& state, const Round& round) const { return apply_round(state, round); }
  /// Region, agent and object names in scenario order (for ferry::check_round and describe_round).
  DiscreteNames names() const;
};

/// Loads and validates a scenario; paths inside are relative to the file. Throws ferry::InputError
/// naming the file, the field path (e.g. `regions[2].radius`) and the value on any problem.
Scenario load_scenario(const std::filesystem::path& path);
/// The same for YAML text that is (or would be) the file `as_path`: relative model paths are resolved
/// against its folder, and messages name it.
Scenario load_scenario_text(const std::string& yaml, const std::filesystem::path& as_path);

/// Checks a round against a discrete state (ferry::check_round in the scenario's names). Returns ""
/// when valid, else the reason.
std::string check_round(const Scenario& scenario, const DiscreteState& state, const Round& round);

/// The first cooperative feature of the scenario, as "objects[1].carriers is 2" or
/// "regions[0].capacity is 3", or "" when every object has one carrier and every region capacity 1.
std::string cooperative_feature(const Scenario& scenario);

}  // namespace ferry::scenario
