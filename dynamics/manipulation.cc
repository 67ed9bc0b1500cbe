#include "dynamics/manipulation.h"

#include <cmath>
#include <sstream>

#include "common/errors.h"
#include "geometry/point_queries.h"
#include "geometry/region_queries.h"

namespace ferry::dynamics {
namespace {

// The object's collision volume (its ellipsoids) at its current pose.
std::vector<geometry::Ellipsoid> object_volume(const Plant& plant, int object) {
  const geometry::KinematicChain& chain = *plant.scenario().objects[object].chain;
  return chain.posed_ellipsoids(chain.link_poses(Eigen::VectorXd(0), plant.object_pose(object)));
}

std::string at_time(const Plant& plant) {
  std::ostringstream out;
  out << " at t = " << plant.time() << " s";
  return out.str();
}

}  // namespace

const char* status_name(ManipulationStatus status) {
  switch (status) {
    case ManipulationStatus::kIdle:
      return "idle";
    case ManipulationStatus::kRunning:
      return "running";
    case ManipulationStatus::kSucceeded:
      return "succeeded";
    case ManipulationStatus::kFailed:
      return "failed";
  }
  return "?";
}

ManipulationController::ManipulationController(const ManipulationOptions& options) : options_(options) {
  FERRY_CHECK(options_.duration > 0 && options_.settle_timeout >= 0);
  FERRY_CHECK(options_.natural_frequency > 0 && options_.damping_ratio > 0);
}

void ManipulationController::start_grasp(Plant& plant, int agent, int object, int region) {
  start(plant, Kind::kGrasp, agent, object, region, nullptr, false);
}

void ManipulationController::start_release(Plant& plant, int agent, int region) {
  start(plant, Kind::kRelease, agent, plant.grasped_object(agent), region, nullptr, false);
}

void ManipulationController::start_cooperative_grasp(Plant& plant, int agent, int object, int region,
                                                     const Eigen::VectorXd& q_grasp) {
  start(plant, Kind::kGrasp, agent, object, region, &q_grasp, true);
}

void ManipulationController::start_cooperative_release(Plant& plant, int agent, int object, int region) {
  start(plant, Kind::kRelease, agent, object, region, nullptr, true);
}

void ManipulationController::start(Plant& plant, Kind kind, int agent, int object, int region,
                                   const Eigen::VectorXd* q_grasp, bool cooperative) {
  const scenario::Scenario& scenario = plant.scenario();
  FERRY_CHECK(agent >= 0 && agent < plant.num_agents());
  FERRY_CHECK(region >= 0 && region < static_cast<int>(scenario.regions.size()));
  kind_ = kind;
  agent_ = agent;
  object_ = object;
  region_ = region;
  cooperative_ = cooperative;
  start_time_ = plant.time();
  margin_ = options_.margin >= 0 ? options_.margin : scenario.simulation.epsilon;
  q_start_ = plant.q(agent);
  q_hold_ = q_start_;
  q_goal_ = q_start_;
  status_ = ManipulationStatus::kRunning;
  failure_.clear();
  const std::string& agent_name = scenario.agents[agent].name;
  if (kind == Kind::kGrasp) {
    FERRY_CHECK(object >= 0 && object < plant.num_objects());
    if (plant.grasped_object(agent) >= 0) {
      return fail("grasp: " + agent_name + " already holds " + scenario.objects[plant.grasped_object(agent)].name);
    }
    for (int other = 0; other < plant.num_agents(); ++other) {
      if (plant.grasped_object(other) == object) {
        return fail("grasp: " + scenario.objects[object].name + " is held by " + scenario.agents[other].name);
      }
    }
    q_goal_ = q_grasp ? *q_grasp : scenario.agents[agent].carrying_configuration(scenario.regions[region]);
  } else if (cooperative) {
    FERRY_CHECK(object >= 0 && object < plant.num_objects());  // the executor dissolves the group before the first update
    q_goal_ = scenario.agents[agent].parking_configuration(scenario.regions[region]);
  } else {
    if (object < 0) return fail("release: " + agent_name + " holds nothing");
    q_goal_ = scenario.agents[agent].parking_configuration(scenario.regions[region]);
  }
  // Refuse before touching the plant: an action that fails at its start leaves no trace.
  if (std::string problem = containment_problem(plant); !problem.empty()) return fail(problem);
  // The detach waits for the first update: the sample taken at the action's start shows the state the
  // previous round ended in (the verifier's one state per instant).
  detach_pending_ = kind == Kind::kRelease && !cooperative;
  // The arm's collision volume overlaps the object near the grasp pose (see the header).
  plant.ignore_collisions(agent, object, true);
}

void ManipulationController::fail(std::string reason) {
  status_ = ManipulationStatus::kFailed;
  failure_ = std::move(reason);
}

void ManipulationController::reference(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                                       Eigen::VectorXd& qdd) const {
  // Minimum-jerk profile s(u) = 10u³ − 15u⁴ + 6u⁵: zero velocity and acceleration at both ends.
  const double T = options_.duration;
  const double u = std::clamp(t / T, 0.0, 1.0);
  const double s = u * u * u * (10 - 15 * u + 6 * u * u);
  const double ds = t < T ? 30 * u * u * (1 - u) * (1 - u) / T : 0;
  const double dds = t < T ? 60 * u * (1 - u) * (1 - 2 * u) / (T * T) : 0;
  const Eigen::VectorXd delta = q_goal_ - q_start_;
  q = q_start_ + s * delta;
  qd = ds * delta;
  qdd = dds * delta;
}

std::string ManipulationController::containment_problem(const Plant& plant) const {
  const scenario::Scenario& scenario = plant.scenario();
  const geometry::KinematicChain& chain = *scenario.agents[agent_].chain;
  std::vector<geometry::Ellipsoid> body = chain.posed_ellipsoids(chain.link_poses(plant.q(agent_)));
  const int held = plant.grasped_object(agent_);
  if (held >= 0) {
    const std::vector<geometry::Ellipsoid> object = object_volume(plant, held);
    body.insert(body.end(), object.begin(), object.end());
  }
  const scenario::Region& region = scenario.regions[region_];
  if (geometry::inside_ball(body, region.ball, margin_)) return "";
  std::ostringstream out;
  out << scenario.agents[agent_].name << (held >= 0 ? " holding " + scenario.objects[held].name : std::string())
      << " left region " << region.name << " (containment margin " << geometry::containment_margin(body, region.ball)
      << " m < ε = " << margin_ << " m)" << at_time(plant);
  return out.str();
}

void ManipulationController::finish(Plant& plant) {
  const scenario::Scenario& scenario = plant.scenario();
  const std::string& object_name = scenario.objects[object_].name;
  if (kind_ == Kind::kGrasp) {
    const geometry::KinematicChain& chain = *scenario.agents[agent_].chain;
    const geometry::Vec3 p_WE = chain.link_poses(plant.q(agent_))[chain.end_effector_link()].translation();
    const double gap = geometry::distance_to_point(object_volume(plant, object_), p_WE);
    if (gap > options_.reach_tolerance) {
      std::ostringstream out;
      out << "grasp: " << object_name << " not reachable: end-effector " << gap << " m from its collision volume"
          << " (tolerance " << options_.reach_tolerance << " m)" << at_time(plant);
      return fail(out.str());
    }
    if (!cooperative_) {  // a group's holders are attached together by form_group
      plant.attach(agent_, object_);
      plant.ignore_collisions(agent_, object_, false);  // attached: the holder rule applies
    }
  } else {
    plant.ignore_collisions(agent_, object_, false);  // backed off: the arm is clear of the object
    const scenario::Region& region = scenario.regions[region_];
    const std::vector<geometry::Ellipsoid> volume = object_volume(plant, object_);
    if (!geometry::inside_ball(volume, region.ball, margin_)) {
      std::ostringstream out;
      out << "release: " << object_name << " is not inside " << region.name << " (containment margin "
          << geometry::containment_margin(volume, region.ball) << " m < ε = " << margin_ << " m)" << at_time(plant);
      return fail(out.str());
    }
  }
  status_ = ManipulationStatus::kSucceeded;
}

Eigen::VectorXd ManipulationController::update(Plant& plant) {
  FERRY_CHECK(status_ != ManipulationStatus::kIdle);
  if (detach_pending_) {
    plant.detach(agent_);
    detach_pending_ = false;
  }
  const double t = plant.time() - start_time_;
  const Eigen::VectorXd q = plant.q(agent_);
  const Eigen::VectorXd qd = plant.qd(agent_);
  Eigen::VectorXd q_ref, qd_ref, qdd_ref;
  reference(t, q_ref, qd_ref, qdd_ref);
  if (status_ == ManipulationStatus::kRunning) {
    if (std::string problem = containment_problem(plant); !problem.empty()) {
      fail(problem);
      q_hold_ = q_ref;
    } else if (t >= options_.duration) {
      const bool settled = (q - q_goal_).cwiseAbs().maxCoeff() <= options_.position_tolerance &&
                           qd.cwiseAbs().maxCoeff() <= options_.velocity_tolerance;
      if (settled) {
        finish(plant);
      } else if (t > time_bound()) {
        std::ostringstream out;
        out << (kind_ == Kind::kGrasp ? "grasp" : "release") << ": did not settle within " << time_bound() << " s (|q − q_goal|∞ = "
            << (q - q_goal_).cwiseAbs().maxCoeff() << ", |q̇|∞ = " << qd.cwiseAbs().maxCoeff() << ")";
        fail(out.str());
      }
      q_hold_ = q_goal_;
    }
  }
  if (status_ != ManipulationStatus::kRunning) {
    q_ref = q_hold_;
    qd_ref.setZero();
    qdd_ref.setZero();
  }
  // Computed torque with the (coupled, once attached) terms of eq. (6b): τ = B̄(q̈_ref + K_d ė + K_p e) + ḡ.
  // Coriolis terms are left out: the references are slow (peak speeds ≈ 2 rad/s).
  const double kp = options_.natural_frequency * options_.natural_frequency;
  const double kd = 2 * options_.damping_ratio * options_.natural_frequency;
  const Eigen::VectorXd acceleration = qdd_ref + kd * (qd_ref - qd) + kp * (q_ref - q);
  return plant.gravity_compensation(agent_) + plant.mass_matrix(agent_) * acceleration;
}

}  // namespace ferry::dynamics
