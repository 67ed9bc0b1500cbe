#pragma once
// The referee: an independent check of a recorded trajectory against Defs. 1–5 of the paper, the
// discrete plan (Def. 7) and the Lyapunov certificate of Lemma 1 (docs/verification.md). It shares no
// code with the controller it judges: it reads the URDFs and poses bodies with its own forward
// kinematics, measures every body–body distance with FCL, and reads only the recorded trajectory.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "geometry/ellipsoid.h"
#include "scenario/scenario.h"
#include "scenario/trajectory.h"

namespace ferry::verify {

struct Options {
  /// Sample mode checks every recorded sample; strict mode also proves every clearance over each
  /// interval between samples (conservative advancement, docs/verification.md §3).
  bool strict = false;
  /// A clearance (body–body distance, distance to a region boundary, workspace margin) counts as
  /// violated when it is below this (in m). 1e-8 m covers FCL's distance overestimate of ≤ 2e-9 m at
  /// its 1e-9 m tolerance (docs/dependencies.md), so a reported pass is not an FCL rounding artefact.
  double clearance_slack = 1e-8;
  /// Defs. 1–2 ("in region" with margin ε) accept a containment margin down to ε minus this (in m):
  /// the farthest-point computation of geometry/ is accurate to ~1e-12 m; 1e-9 m absorbs the
  /// rounding of a body placed exactly at margin ε by another program.
  double containment_tolerance = 1e-9;
  /// Lemma 1: V may rise above its running minimum within a round by at most
  /// lyapunov_absolute + lyapunov_relative·|V| (discrete-time integration adds O(dt²) energy per step;
  /// 1e-6 relative is a thousand times the drift of a 1 kHz semi-implicit Euler step at the paper's gains).
  double lyapunov_absolute = 1e-9;
  double lyapunov_relative = 1e-6;
  /// Def. 4's grasp is rigid: a held object's pose in its carrier's end-effector frame may change by
  /// this (m, and per rotation-matrix entry) from the sample where the grasp began (recorded poses are
  /// exact to ~1e-15; the plant's rigid grasp has no sag).
  double grasp_tolerance = 1e-6;
  /// grasp_tolerance for a cooperative object's further holders (every holder after the first in agent
  /// order). The plant closes their grasps with a velocity-level constraint (docs/dynamics.md
  /// "Cooperative groups"), which lets the pivots part by O(a·dt²) per step before its error reduction
  /// pulls them back: measured 1.5e-6 m while the bundled transport accelerates (docs/verification.md
  /// §6). A holder slipping at 1 cm/s passes this in 1 ms; grasp_point_tolerance stays 1e-3.
  double closed_grasp_tolerance = 1e-5;
  /// Grasp integrity of a cooperative group (objects with carriers ≥ 2): every holder's end-effector
  /// frame origin stays within this (m) of its grasp point on the object while it holds — the bound the
  /// closed-chain plant is required to keep (docs/dynamics.md "Cooperative groups": measured 5e-9 m).
  double grasp_point_tolerance = 1e-3;
  /// A coordinate may exceed its URDF limit (lower/upper of a prismatic or revolute joint) by this
  /// (m or rad): the plant's limit constraint is solved to Bullet's tolerance, not exactly.
  double joint_limit_tolerance = 1e-6;
  /// Strict mode: bound on every joint acceleration (m/s² or rad/s²) between samples. 0 (the default):
  /// derived per agent from its URDF (efforts, masses, inertias, gravity; docs/verification.md §3.1).
  /// > 0: an assumption stated in the report. Together with the recorded endpoint velocities it bounds
  /// the joint speeds over an interval; an interval whose recorded mean acceleration |Δq̇|/h exceeds it
  /// contradicts it and is not proven.
  double max_joint_acceleration = 0.0;
  /// Gravity of the plant that produced the trajectory (m/s², world frame), for the derived bound.
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);
  /// Strict mode: an interval piece shorter than this (in s) that is still not proven is reported.
  double min_subinterval = 1e-7;
  /// Strict mode: maximal bisection depth per interval.
  int max_bisection_depth = 20;
};

enum class Mode { kSample, kStrict };

/// pass: every clause proven (sample mode: at every sample; strict: at every instant). fail: a
/// violation was found, with its witness. unproven: no violation found, but some clause could not be
/// proven somewhere (the report's `unproven` entries say where and why).
enum class Verdict { kPass, kFail, kUnproven };

/// One body part named in a violation, with the pose that reproduces it (all in SI units).
struct BodyPart {
  std::string kind;        ///< "agent" or "object"
  std::string name;        ///< agent or object name
  std::string link;        ///< link name of the ellipsoid (joint limits: the joint's child link)
  int ellipsoid = -1;      ///< index of the ellipsoid within its link (-1 for a joint limit)
  std::string joint;       ///< joint-limit violations: the joint's name ("" otherwise)
  std::string carried_by;  ///< for a held object: the carrier's name ("" otherwise)
  Eigen::VectorXd q;       ///< agent: its configuration at the worst time (m, rad); empty for objects
  geometry::Pose X_WO = geometry::Pose::Identity();  ///< object: its pose at the worst time
  geometry::Ellipsoid ellipsoid_W = geometry::Ellipsoid::sphere(geometry::Vec3::Zero(), 1.0);  ///< posed, in W
};

/// Consecutive samples (or intervals) with the same violation of the same bodies, as one entry.
struct Violation {
  std::string clause;   ///< see docs/verification.md §2 for the list
  int round = -1;
  double t_first = 0, t_last = 0;  ///< s
  int occurrences = 0;             ///< samples (sample mode) or interval pieces (strict mode)
  double t_worst = 0;              ///< s: time of the most negative value
  /// The measured quantity at t_worst minus its threshold's reference (in m, or dimensionless for
  /// "lyapunov"): a signed distance, a clearance to a boundary, a containment margin.
  double value = 0;
  double threshold = 0;  ///< the value had to be ≥ this (m; Lyapunov: see detail)
  /// What `value` measures: "distance" (signed, FCL), "boundary clearance" (to ∂π, signed),
  /// "containment margin" (r − farthest distance), "phi margin" (1 − φ), "V decrease" (V_min − V),
  /// "joint limit margin" (min(q − lower, upper − q)), "centre depth" (continuity), "grasp drift",
  /// "grasp point distance" (a cooperative holder's end-effector from its grasp point, negated),
  /// or "" for discrete violations.
  std::string quantity;
  std::string region;    ///< the region (or "workspace") involved, "" if none
  std::vector<BodyPart> bodies;
  bool between_samples = false;  ///< found by strict mode at an interpolated time
  std::string detail;
};

/// Smallest clearance per pair class in a round (in m); +inf when the class had no pair.
struct ClearanceSummary {
  double agent_agent = std::numeric_limits<double>::infinity();
  double agent_object = std::numeric_limits<double>::infinity();
  double object_object = std::numeric_limits<double>::infinity();
  /// Moving bodies to the boundaries ∂π_m they must not meet (Def. 3, Def. 5 (i)).
  double region_boundary = std::numeric_limits<double>::infinity();
  /// Bodies that must stay inside a region (grasp/release, idle): containment margin minus ε.
  double region_containment = std::numeric_limits<double>::infinity();
  /// Workspace containment margin r_0 − farthest distance from p_0.
  double workspace = std::numeric_limits<double>::infinity();
  /// Self-contact pairs: non-adjacent links of one agent, a carried object and its carrier's links
  /// other than the end-effector's body.
  double self_contact = std::numeric_limits<double>::infinity();
  /// Joint limits: min over coordinates of (q − lower, upper − q), in m or rad.
  double joint_limit = std::numeric_limits<double>::infinity();
};

struct RoundReport {
  int index = 0;
  std::string actions;  ///< human-readable, e.g. "a1: transport o1 pi1->pi2; a2: goto pi2->pi1"
  Verdict verdict = Verdict::kPass;
  bool pass = true;  ///< verdict == kPass
  double t_start = 0, t_end = 0;  ///< s
  int samples = 0;
  ClearanceSummary min_clearance;
  std::string lyapunov;  ///< "checked (n samples)" or "skipped: <why>"
  int violations = 0;
  int unproven = 0;  ///< entries of Report::unproven in this round
  /// Strict mode: intervals proven at once, proven after bisection, and not proven (a violation or an
  /// unproven entry).
  int intervals_direct = 0, intervals_bisected = 0, intervals_failed = 0;
};

struct Report {
  Verdict verdict = Verdict::kPass;
  bool pass = true;  ///< verdict == kPass
  Mode mode = Mode::kSample;
  std::string scenario;
  double epsilon = 0;  ///< ε of Defs. 1–2 used (m)
  int samples = 0;
  std::vector<RoundReport> rounds;
  std::vector<Violation> violations;
  /// What could not be proven (strict mode), in the same form: clause, round, [t_first, t_last], bodies
  /// and, in `detail`, why.
  std::vector<Violation> unproven;
  /// The physical bounds the verdict relies on (strict mode), one sentence each, e.g. the joint
  /// acceleration bound per agent and what it was derived from.
  std::vector<std::string> bounds;
  /// Strict mode: intervals whose recorded mean acceleration exceeded the acceleration bound.
  int acceleration_bound_exceeded = 0;
  Options options;
};

/// Checks `trajectory` against the scenario and the rounds it should execute (from a plan, the
/// scenario's explicit rounds or the sidecar). Throws ferry::InputError when the trajectory does not
/// fit the scenario (sizes, round indices, non-finite or decreasing times, grasp indices).
/// `progress` (may be empty) is called after each sample with the samples checked so far and the
/// total, for a progress display; it does not change the report.
using SampleProgress = std::function<void(int checked, int total)>;
Report verify(const scenario::Scenario& scenario, const scenario::Trajectory& trajectory,
              const std::vector<scenario::Round>& expected_rounds, const Options& options, const SampleProgress& progress = {});

/// The report as JSON text (docs/verification.md §5); numbers round-trip exactly.
std::string report_json(const Report& report);
/// A few lines for a human: verdict, mode, per-round minima, the first violations.
std::string report_summary(const Report& report);

const char* mode_name(Mode mode);
const char* verdict_name(Verdict verdict);  ///< "pass", "fail", "unproven"

}  // namespace ferry::verify
