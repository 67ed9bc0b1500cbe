#pragma once
// Strict mode: proof that an item's clearance holds over a whole interval between two samples
// (docs/verification.md §3). The motion between samples is not recorded, so it is bounded:
//   - agents: |q̇_j(t)| ≤ ω_j = max((|q̇_j(t_k)| + |q̇_j(t_k+1)| + a_j h)/2, |Δq_j|/h), with a_j the
//     joint acceleration bound of the interval (acceleration_bound.h, or a stated assumption); an
//     interval whose recorded mean acceleration |Δq̇_j|/h exceeds a_j contradicts the bound and is
//     not proven for that agent;
//   - held objects move rigidly with their carrier's end-effector; an object grasped between the
//     samples rests until the grasp and then moves with its grasper, so it is never faster than a
//     held one;
//   - a free object whose recorded pose is the same at both samples is at rest (nothing touches it:
//     every contact item with it is proven over the interval); one that moved is not proven.
// A point of an agent element then moves at most Σ_j lever_j |Δq_j| (body_model.h). The prover first
// tries conservative advancement from both samples; where that does not cover the interval it
// bisects, posing the bodies at the interpolated configuration of each piece's midpoint and
// widening by the deviation a true trajectory can have from the interpolation.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "geometry/ellipsoid.h"
#include "scenario/trajectory.h"
#include "verify/internal/body_model.h"
#include "verify/internal/checks.h"

namespace ferry::verify::internal {

struct IntervalOutcome {
  enum class Status { kProvenDirect, kProvenBisected, kContact, kUnproven } status = Status::kProvenDirect;
  double t = 0;      ///< s: where the proof failed (the piece's midpoint)
  double value = 0;  ///< item value at the interpolated configuration there (m)
  double margin = 0; ///< value minus the motion allowance (m); < threshold when unproven
};

class IntervalProver {
 public:
  IntervalProver(const scenario::Scenario& scenario, const BodyModel& model, const ItemEvaluator& evaluator,
                 double min_subinterval, int max_depth);

  /// What the recorded data allow on the current interval: agents whose recorded mean acceleration
  /// exceeds the bound (coordinate, mean acceleration, bound), and free objects that moved (or objects
  /// grasped in between that moved farther than their grasper allows).
  struct Untrusted {
    struct Agent {
      int agent, coordinate;
      double mean_acceleration, bound;
    };
    std::vector<Agent> agents;
    std::vector<int> moving_free_objects;
  };
  /// Sets up the motion bounds between samples s0 and s1 (E0: the bodies posed at s0), with
  /// acceleration[i] the bound on agent i's joint accelerations over the interval.
  const Untrusted& begin_interval(const scenario::TrajectorySample& s0, const scenario::TrajectorySample& s1,
                                  const std::vector<PosedEllipsoid>& E0, const std::vector<Eigen::VectorXd>& acceleration);
  /// False when the element's motion on the interval is not bounded (its agent or carrier contradicts
  /// its acceleration bound, or it belongs to a free object that moved): its items are not proven.
  bool bounded(int element) const { return std::isfinite(speed_[element]); }
  /// False when agent i's recorded data contradict its acceleration bound on the interval, or it has none.
  bool agent_bounded(int agent) const;
  /// Proves the item on the current interval, given its exact or lower-bound values at both samples.
  IntervalOutcome prove(const Item& item, double value0, double value1);
  /// True when the cheap values (lower bounds at both samples) already prove the item.
  bool covered(const Item& item, double value0, double value1) const;

  /// The bodies posed at the interpolated time of the last failure (for the report).
  const std::vector<PosedEllipsoid>& failure_pose() const { return scratch_; }
  Eigen::VectorXd interpolated_q(int agent, double tau) const;
  /// ω of agent i's coordinates on the current interval: |q̇_j(t)| ≤ ω_j throughout (m/s, rad/s).
  const Eigen::VectorXd& joint_speed_bounds(int agent) const { return omega_[agent]; }
  double interval_length() const { return h_; }
  geometry::Pose interpolated_object_pose(int object, double tau) const;

 private:
  double speed_bound(int element) const;  ///< m/s over the whole interval
  double radius(int element, double a, double b) const;  ///< m, piece [a, b] anchored at its midpoint
  double deviation_from_interpolation(int agent, int j, double tau) const;
  void pose_at(const Item& item, double tau);
  IntervalOutcome bisect(const Item& item, double a, double b, int depth);

  const scenario::Scenario& scenario_;
  const BodyModel& model_;
  const ItemEvaluator& evaluator_;
  double min_subinterval_;
  int max_depth_;

  // Current interval.
  const scenario::TrajectorySample* s0_ = nullptr;
  const scenario::TrajectorySample* s1_ = nullptr;
  double h_ = 0;
  std::vector<Eigen::VectorXd> omega_;     ///< per agent, per coordinate: speed bound
  std::vector<int> carrier_;               ///< per object: agent holding it at both samples, or -1
  std::vector<int> grasper_;               ///< per object: agent that grasps it between the samples, or -1
  std::vector<geometry::Pose> X_EO_;       ///< per held object: pose in its carrier's end-effector
  std::vector<double> speed_;              ///< per element: speed_bound() of the current interval
  std::vector<std::vector<LeverTerm>> carried_levers_;  ///< per element (objects only)
  std::vector<PosedEllipsoid> scratch_;
  std::vector<char> agent_untrusted_, object_moving_;
  Untrusted untrusted_;
};

}  // namespace ferry::verify::internal
