#pragma once
// The multi-agent navigation function (5) of the paper for one synchronized round:
//
//     φ(q̃) = γ / (γ^κ + β_obs · Π_i δ^i)^{1/κ},
//
// over the stacked coordinates q̃ of the moving agents (transitions Z and transports V). Every length
// is divided by the workspace radius r_0 before γ and β are formed, and φ is evaluated in log space
// with an analytic gradient (docs/math.md §1.3–§1.4), because with the paper's numbers (r_0 = 10 m, κ = 7) a
// naive evaluation rounds φ to exactly 1.0 and its gradient to ~1e-11 (docs/math.md §8 R1). docs/control.md
// lists the obstacle sets, goals, normalizations and deviations from the paper.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/ellipsoid.h"
#include "geometry/kinematic_chain.h"
#include "scenario/scenario.h"

namespace ferry::navfn {

/// Tuning of (5) beyond the scenario's κ. Defaults are documented in docs/control.md.
struct NavigationOptions {
  double kappa = 7.0;  ///< κ of eq. (5)
  /// Normalized separation u_c = s/r_0 beyond which a pair or boundary factor saturates at exactly 1
  /// (see `saturate` in point_world.h). 0.1 = 1 m in the paper's 10 m workspace: with 0.05 the head-on
  /// swap of the Sec. 5 LTL scenario brakes so hard near contact (4 mm) that the 1 ms integration step
  /// adds measurable energy (V rose by 0.08 J); with 0.1 the closest approach is 5 cm and V decreases.
  double cutoff = 0.1;
  /// Normalized distance to a URDF joint limit (in units of Λ: r_0 for prismatic, 1 rad for revolute
  /// coordinates) beyond which that limit's factor of β is exactly 1 (docs/control.md, joint limits).
  double joint_limit_cutoff = 0.2;
  /// Weight of the joint-space goal term w·|Λ⁻¹(q − q_goal)|², Λ = r_0 for prismatic and 1 rad for
  /// revolute coordinates; it makes the goal a unique non-degenerate minimum (docs/math.md §7).
  double joint_goal_weight = 0.01;
  /// γ is divided by this constant (dimensionless, > 0); the round executor sets it with
  /// normalize_gamma_at so that γ starts at 1 (or below, see plateau_floor) — equivalent to scaling β
  /// by gamma_scale^κ, which keeps the NF property.
  double gamma_scale = 1.0;
  /// ρ: the smallest plateau ratio β/γ^κ that normalize_gamma_at leaves at the normalization point
  /// (docs/control.md, "The plateau floor"). Where β/γ^κ ≪ 1, φ ≈ 1 − β/(κγ^κ) and the goal term's
  /// pull is scaled down by that ratio: with three carried cubes (whose self pairs with their
  /// carriers are active all round) β was 1.5e-3 at γ = 1 and 8 agents crept at 1 cm/s for 120 s.
  double plateau_floor = 0.1;
  /// Name the smallest factor's pair in every evaluation (always named on contact).
  bool name_smallest_factor = false;
};

/// One agent moving in the round (Z ∪ V of Sec. 4.1).
struct MovingAgent {
  int agent = -1;  ///< scenario index
  std::string name;
  const geometry::KinematicChain* chain = nullptr;  ///< not owned
  /// The carried object (transport, V): its ellipsoids in the object frame, and the object frame in
  /// the end-effector frame. Empty for a transition.
  int carried_object = -1;
  std::string carried_name;
  std::vector<geometry::Ellipsoid> carried_ellipsoids_O;
  geometry::Pose X_EO = geometry::Pose::Identity();
  /// The goal of γ: the end-effector origin (transition) or the carried object's origin (transport)
  /// must reach goal_point_W (in m); q_goal is the configuration where it does (Assumption 1:
  /// parking or carrying configuration of the goal region).
  geometry::Vec3 goal_point_W = geometry::Vec3::Zero();
  Eigen::VectorXd q_goal;
  /// The stall escape (docs/control.md): when set, the point term of γ is eᵀ M e instead of |e|²,
  /// e = p − goal_point_W, with M symmetric and 0 < M ≤ I, so the goal stays the unique minimum and γ
  /// (hence φ and V) can only decrease when M is switched on. Unset: the plain |e|².
  std::optional<geometry::Mat3> goal_metric;
  int goal_region = -1;
  int start_region = -1;
  /// Regions that are solid obstacles for this agent: every region except its start and goal.
  std::vector<int> avoided_regions;
  /// Pairs (i, j) of this agent's own bodies (indices into its body list: the chain's ellipsoids in
  /// `ellipsoid_ids()` order, then the carried object's) that must stay apart.
  std::vector<std::pair<int, int>> self_pairs;
  /// A holder of a cooperative group (navfn/cooperative_navigation.h): the group's index in the
  /// scene, -1 for an agent on its own; and per body (same order as self_pairs), whether the grasp
  /// holds it rigid with the group's object (the end-effector's rigid links, the carried object).
  int group = -1;
  std::vector<bool> grasp_fixed;
};

/// True when the rigid grasp of a cooperative group fixes the relative pose of body i of mover A and
/// body j of mover B: both in one group and both rigid with its object. Such pair terms are left out of (5).
inline bool grasp_fixes_pair(const MovingAgent& A, int i, const MovingAgent& B, int j) {
  return A.group >= 0 && A.group == B.group && A.grasp_fixed[i] && B.grasp_fixed[j];
}

/// A body that does not move during the round: an idle agent's ellipsoid, a free object's.
struct StaticBody {
  std::string name;
  geometry::Ellipsoid ellipsoid;  ///< world frame
};

/// Everything (5) needs for one round. Built by `build_navigation_scene`, or by hand in tests.
struct NavigationScene {
  geometry::Ball workspace;                 ///< W = B(p_0, r_0)
  std::vector<scenario::Region> regions;    ///< all regions of the scenario
  std::vector<MovingAgent> agents;
  std::vector<StaticBody> obstacles;
  NavigationOptions options;
};

/// Value of (5) and its gradient.
struct NavigationValue {
  bool contact = false;  ///< some factor of β_obs·Πδ is ≤ 0: a collision or a boundary violation
  double phi = 1.0;            ///< φ ∈ [0, 1); 1 on contact
  double one_minus_phi = 0.0;  ///< 1 − φ without cancellation
  double log_phi = 0.0;        ///< log φ (−∞ at the goal)
  double gamma = 0.0;          ///< normalized γ (after gamma_scale)
  double log_beta = 0.0;       ///< Σ log of every factor of β_obs·Πδ
  /// ∂φ/∂q_i per moving agent (in 1/m for prismatic, 1/rad for revolute coordinates); zero on contact.
  std::vector<Eigen::VectorXd> gradient;
  /// The ingredients of the direction d(q) of docs/math.md §1.3, per agent: ∇γ and Σ_j ∇β_j/β_j.
  std::vector<Eigen::VectorXd> gradient_gamma, gradient_log_beta;
  /// The smallest factor (a saturated pair, boundary or joint-limit term, dimensionless), which pair it
  /// is (named on contact or with options.name_smallest_factor; "" otherwise), and that pair's signed
  /// separation s (in m; for the boundary, the conservative gap; for a joint limit, the distance of the
  /// coordinate to it in m or rad).
  double min_factor = 1.0;
  std::string min_factor_pair;
  double min_factor_separation = 0.0;
  int num_factors = 0;
  /// Per moving agent: the smallest factor between it and anything else (other movers, static bodies,
  /// regions, the boundary; not its self pairs or joint limits), 1 when none is within the cutoff.
  /// The executor's proximity damping reads it.
  std::vector<double> min_factor_of_agent;
  /// Per moving agent: Σ ∇_{q_i} log of the factors that min_factor_of_agent ranges over (in 1/m, 1/rad).
  /// It points away from what is near the agent; the proximity damping acts along it.
  std::vector<Eigen::VectorXd> gradient_log_beta_external;
};

/// Evaluates (5) at q (one vector per moving agent, in scene order). Never throws for a contact: it
/// reports it (contact = true, min_factor ≤ 0 names the pair).
NavigationValue evaluate_navigation(const NavigationScene& scene, const std::vector<Eigen::VectorXd>& q);

/// The same evaluation, repeated (once per simulation step) without reallocating its working memory.
/// Keeps a reference to the scene, whose options and goals may change between evaluations (e.g. its
/// gamma_scale, a goal metric) but not its bodies: the ellipsoids' shapes are read at the first one.
class NavigationEvaluator {
 public:
  explicit NavigationEvaluator(const NavigationScene& scene);
  ~NavigationEvaluator();
  NavigationEvaluator(const NavigationEvaluator&) = delete;
  NavigationEvaluator& operator=(const NavigationEvaluator&) = delete;
  /// Bit for bit evaluate_navigation(scene, q); valid until the next call.
  const NavigationValue& evaluate(const std::vector<Eigen::VectorXd>& q);
  /// Moving agent a's link poses X_WL at the q of the last evaluate (its chain's link_poses).
  const std::vector<geometry::Pose>& link_poses(int a) const;

 private:
  struct Workspace;  // posed bodies, Jacobians, scratch vectors (navigation_function.cc)
  const NavigationScene& scene_;
  std::unique_ptr<Workspace> workspace_;
};

/// Pairs of ellipsoids of a chain on links that are neither rigidly connected (fixed joints) nor
/// adjacent across one movable joint: the non-adjacent self pairs of Sec. 4.1. With `carried_count`
/// extra bodies attached to the end-effector (a held object), those are paired with every chain
/// ellipsoid not rigidly attached to the end-effector.
std::vector<std::pair<int, int>> self_collision_pairs(const geometry::KinematicChain& chain, int carried_count);

/// Per link of the chain: true when it is joined to the end-effector link by fixed joints only (it
/// moves rigidly with the end-effector, and so with a held object).
std::vector<bool> rigid_with_end_effector(const geometry::KinematicChain& chain);

/// Builds the scene of one round (Sec. 4.1 obstacle lists with the fixes of docs/math.md §7): moving agents
/// are the round's goto and transport actions; idle agents (with what they hold) and free objects are
/// static obstacles; agents grasping or releasing, and their objects, are left out because their
/// regions are obstacles. `q` and `object_poses` are the current configurations of every agent and
/// object of the scenario (for the static bodies). Throws ferry::InputError for a round whose moving
/// agents' start or goal configurations are missing.
NavigationScene build_navigation_scene(const scenario::Scenario& scenario, const scenario::DiscreteState& state,
                                       const scenario::Round& round, const std::vector<Eigen::VectorXd>& q,
                                       const std::vector<geometry::Pose>& object_poses,
                                       const NavigationOptions& options);

/// Sets options.gamma_scale so that γ(q) = 1 at the given configuration (the round's start), or, if
/// β(q) < options.plateau_floor there, so that β(q)/γ(q)^κ = plateau_floor (γ(q) < 1): the
/// normalization the round executor uses (docs/control.md). Leaves the scale alone if γ(q) = 0.
void normalize_gamma_at(NavigationScene& scene, const std::vector<Eigen::VectorXd>& q);

/// The goal metric of the stall escape for an agent heading along `heading_W` (its goal direction;
/// only the horizontal part counts): eigenvalue 1 along the heading turned 45° to the left (about +z)
/// and along z, `anisotropy` ∈ (0, 1) along the heading turned 45° to the right. Its pull M(goal − p)
/// leans (1 − a)/2 to the left of the heading: agents meeting head-on, or crossing a point, swerve
/// the same way round instead of stopping in a symmetric saddle.
geometry::Mat3 escape_goal_metric(const geometry::Vec3& heading_W, double anisotropy);

/// The moving agents' part of the scenario-wide configuration list, in scene order.
std::vector<Eigen::VectorXd> moving_configurations(const NavigationScene& scene,
                                                   const std::vector<Eigen::VectorXd>& q_all);

/// Where the goal term's point is at q (end-effector origin or carried object origin, in m).
geometry::Vec3 tracked_point(const MovingAgent& agent, const Eigen::VectorXd& q);
/// The same from the agent's link poses at q (X_WL = chain.link_poses(q)).
geometry::Vec3 tracked_point(const MovingAgent& agent, const std::vector<geometry::Pose>& X_WL);

/// Posed bodies of a moving agent at q: the chain's ellipsoids, then the carried object's (world frame).
std::vector<geometry::Ellipsoid> moving_bodies(const MovingAgent& agent, const Eigen::VectorXd& q);

}  // namespace ferry::navfn
