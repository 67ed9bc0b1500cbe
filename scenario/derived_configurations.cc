#include "scenario/derived_configurations.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/errors.h"
#include "geometry/pair_queries.h"
#include "geometry/point_queries.h"
#include "geometry/region_queries.h"
#include "scenario/self_contact.h"

namespace ferry::scenario {
namespace {
using geometry::Ellipsoid;
using geometry::Pose;
using geometry::Vec3;

constexpr double kPi = 3.14159265358979323846;
// Fractions of a joint's range kept free at each of its limits: a parked agent starts every goto
// from its park, and the controller treats a joint limit as an obstacle (a park 5 % from a limit let
// the arm swing into it on a long goto); a carry must often reach far (down to the floor).
constexpr double kParkLimitMargin = 0.25;
// Room (m) a derived spot leaves around every parked agent: an agent leaving a region must steer its
// arm around the object (with only epsilon = 1 cm the bundled arm grazed it on the way out).
constexpr double kSpotClearance = 0.1;
constexpr double kCarryLimitMargin = 0.05;

// The agent's q in `region` for an offset relative to the region centre (base joints shifted by the
// centre's x and y), as Agent::parking_configuration does for the stored offset.
Eigen::VectorXd in_region(const Agent& agent, const Eigen::VectorXd& offset, const Region& region) {
  Eigen::VectorXd q = offset;
  q[agent.base_x] += region.ball.center.x();
  q[agent.base_y] += region.ball.center.y();
  return q;
}

std::vector<Ellipsoid> agent_body(const Agent& agent, const Eigen::VectorXd& offset, const Region& region) {
  return agent.chain->posed_ellipsoids(agent.chain->link_poses(in_region(agent, offset, region)));
}

std::vector<Ellipsoid> object_body(const Object& object, const Region& region) {
  return object.chain->posed_ellipsoids(object.chain->link_poses(Eigen::VectorXd(0), object.rest_pose(region)));
}

double body_distance(const std::vector<Ellipsoid>& a, const std::vector<Ellipsoid>& b) {
  double d = std::numeric_limits<double>::infinity();
  for (const Ellipsoid& ea : a)
    for (const Ellipsoid& eb : b) d = std::min(d, geometry::distance(ea, eb));
  return d;
}

// The smallest containment margin of a body over all regions: Defs. 1-2 need it >= epsilon.
template <typename BodyInRegion>
double worst_margin(const std::vector<Region>& regions, BodyInRegion body_in) {
  double margin = std::numeric_limits<double>::infinity();
  for (const Region& region : regions) margin = std::min(margin, geometry::containment_margin(body_in(region), region.ball));
  return margin;
}

// Bounds of the region-relative offsets: every coordinate within its URDF limits in every region
// (the base joints carry the region centre) and, for the other joints, `limit_margin` of its range
// away from them (a configuration on a limit leaves the plant no room to settle and the verifier none
// to prove the limit between samples), the base within the largest region radius of the centre,
// other unbounded coordinates within one turn or one region radius.
void offset_bounds(const Agent& agent, const std::vector<Region>& regions, double limit_margin, Eigen::VectorXd& lower,
                   Eigen::VectorXd& upper) {
  const int n = agent.chain->num_positions();
  double max_radius = 0, min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
  for (const Region& r : regions) {
    max_radius = std::max(max_radius, r.ball.radius);
    min_x = std::min(min_x, r.ball.center.x());
    max_x = std::max(max_x, r.ball.center.x());
    min_y = std::min(min_y, r.ball.center.y());
    max_y = std::max(max_y, r.ball.center.y());
  }
  lower.resize(n);
  upper.resize(n);
  for (int j = 0; j < n; ++j) {
    const geometry::Joint& joint = agent.chain->joint_of_position(j);
    const double reach = joint.type == geometry::JointType::kRevolute ? kPi : max_radius;
    lower[j] = std::max(joint.lower, -reach);
    upper[j] = std::min(joint.upper, reach);
    if (joint.lower > -1e300 && joint.upper < 1e300) {
      const double keep = limit_margin * (joint.upper - joint.lower);
      lower[j] = std::max(lower[j], joint.lower + keep);
      upper[j] = std::min(upper[j], joint.upper - keep);
    }
    if (j == agent.base_x) {
      lower[j] = std::max(joint.lower - min_x, -max_radius);
      upper[j] = std::min(joint.upper - max_x, max_radius);
    } else if (j == agent.base_y) {
      lower[j] = std::max(joint.lower - min_y, -max_radius);
      upper[j] = std::min(joint.upper - max_y, max_radius);
    }
  }
}

// Lexicographic score of a search point: fewer broken constraints first, then a smaller value.
struct Score {
  int violations = 0;
  double value = 0;
  bool better_than(const Score& other) const {
    return violations != other.violations ? violations < other.violations : value < other.value - 1e-12;
  }
};

// Bounds on the searches' work, so that a scenario whose configurations cannot be derived fails in
// seconds: sweeps of one compass search, and spot candidates tried for a grasp (each a carry search).
constexpr int kMaxSweeps = 2000;
constexpr int kMaxGraspCandidates = 20;

// Compass (coordinate pattern) search: try ±step along each coordinate in order, move to the first
// point that scores better, halve the steps when none does; stop when every step is below 1e-7.
// Deterministic, needs no derivatives, and keeps every iterate inside [lower, upper].
template <typename ScoreOf>
Eigen::VectorXd compass_search(Eigen::VectorXd x, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, ScoreOf score_of) {
  Eigen::VectorXd step = (upper - lower) / 4;
  Score best = score_of(x);
  for (int sweep = 0; sweep < kMaxSweeps && step.maxCoeff() > 1e-7; ++sweep) {
    bool moved = false;
    for (int j = 0; j < x.size() && !moved; ++j) {
      for (const double sign : {1.0, -1.0}) {
        Eigen::VectorXd y = x;
        y[j] = std::clamp(x[j] + sign * step[j], lower[j], upper[j]);
        if (y[j] == x[j]) continue;
        const Score s = score_of(y);
        if (s.better_than(best)) {
          x = y;
          best = s;
          moved = true;
          break;
        }
      }
    }
    if (!moved) step /= 2;
  }
  return x;
}

std::string metres(double value) {
  std::ostringstream out;
  out.precision(4);
  out << value << " m";
  return out.str();
}

std::string point(const Vec3& p) {
  std::ostringstream out;
  out.precision(4);
  out << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return out.str();
}

}  // namespace

std::string end_effector_phrase(const geometry::KinematicChain& chain) {
  const std::string link = "end-effector link '" + chain.links()[chain.end_effector_link()].name + "'";
  return chain.end_effector_declared()
             ? link
             : link + " (the URDF's last leaf link, taken because it has no <ferry_end_effector link=\"...\"/>)";
}

GraspReach grasp_reach(const Agent& agent, const Eigen::VectorXd& carry_offset, const Object& object, const Region& region) {
  GraspReach reach;
  const std::vector<Pose> X_WL = agent.chain->link_poses(in_region(agent, carry_offset, region));
  reach.p_WE = X_WL[agent.chain->end_effector_link()].translation();
  reach.p_WO = object.rest_pose(region).translation();
  reach.to_volume = geometry::distance_to_point(object_body(object, region), reach.p_WE);
  reach.to_origin = (reach.p_WE - reach.p_WO).norm();
  return reach;
}

double floor_rest_height(const Object& object) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const geometry::Visual& visual : object.chain->links().front().visuals) {
    if (visual.shape != geometry::Visual::Shape::kBox) continue;
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 c((corner & 1 ? 0.5 : -0.5) * visual.size.x(), (corner & 2 ? 0.5 : -0.5) * visual.size.y(),
                   (corner & 4 ? 0.5 : -0.5) * visual.size.z());
      lowest = std::min(lowest, (visual.X_LV * c).z());
    }
  }
  FERRY_CHECK(std::isfinite(lowest));  // the loader requires a visual box of every object
  return -lowest;
}

Derived derive_park(const Agent& agent, const std::vector<const Object*>& placed, const DerivationContext& context) {
  const std::vector<Region>& regions = *context.regions;
  Eigen::VectorXd lower, upper;
  offset_bounds(agent, regions, kParkLimitMargin, lower, upper);
  // Self-contact and contact with an object at its spot do not depend on the region (both translate
  // with its centre), so the first region decides them.
  const Region& reference = regions.front();
  auto score_of = [&](const Eigen::VectorXd& offset) {
    Score s;
    s.violations = self_contact(*agent.chain, in_region(agent, offset, reference)).empty() ? 0 : 1;
    const std::vector<Ellipsoid> body = agent_body(agent, offset, reference);
    for (const Object* object : placed) s.violations += body_distance(body, object_body(*object, reference)) > 0 ? 0 : 1;
    s.value = -worst_margin(regions, [&](const Region& r) { return agent_body(agent, offset, r); });
    return s;
  };
  // Containment has several local optima (an arm raised or lowered): search from the base at the
  // region centre with every other coordinate at 0 (or its nearest bound), then at 1/4, 1/2 and 3/4
  // of its range, and keep the best end (the first of equals).
  Derived result;
  Score s;
  for (const double fraction : {-1.0, 0.25, 0.5, 0.75}) {
    Eigen::VectorXd start = Eigen::VectorXd::Zero(agent.chain->num_positions());
    for (int j = 0; j < start.size(); ++j)
      if (j != agent.base_x && j != agent.base_y)
        start[j] = fraction < 0 ? std::clamp(0.0, lower[j], upper[j]) : lower[j] + fraction * (upper[j] - lower[j]);
    const Eigen::VectorXd end = compass_search(start, lower, upper, score_of);
    const Score end_score = score_of(end);
    if (result.value.size() == 0 || end_score.better_than(s)) {
      result.value = end;
      s = end_score;
    }
  }
  const std::string contact = self_contact(*agent.chain, in_region(agent, result.value, reference));
  if (!contact.empty())
    result.problem = "every parking configuration tried has self-contact (" + contact + ")";
  else if (s.violations > 0)
    result.problem = "every parking configuration tried touches an object at its spot";
  else if (-s.value < context.epsilon)
    result.problem = "the best parking configuration found keeps the body only " + metres(-s.value) +
                     " inside the regions, less than epsilon = " + metres(context.epsilon) + " (Defs. 1-2)";
  return result;
}

Derived derive_carry(const Agent& agent, const Object& object, const DerivationContext& context) {
  const std::vector<Region>& regions = *context.regions;
  Eigen::VectorXd lower, upper;
  offset_bounds(agent, regions, kCarryLimitMargin, lower, upper);
  const Region& reference = regions.front();
  // Held, the object stays where it rests: X_EO is taken at this configuration (Def. 4).
  const std::vector<Ellipsoid> held = object_body(object, reference);
  const Vec3 p_WO = object.rest_pose(reference).translation();
  auto score_of = [&](const Eigen::VectorXd& offset) {
    Score s;
    const Eigen::VectorXd q = in_region(agent, offset, reference);
    s.violations = self_contact(*agent.chain, q, held, object.name).empty() ? 0 : 1;
    // Twice epsilon: room to spare, since the search would otherwise stop on the boundary of Defs. 1-2,
    // where the verifier cannot prove the margin between samples.
    const double margin = worst_margin(regions, [&](const Region& r) { return agent_body(agent, offset, r); });
    if (margin < 2 * context.epsilon) ++s.violations;
    s.value = (agent.chain->link_poses(q)[agent.chain->end_effector_link()].translation() - p_WO).norm();
    return s;
  };
  Derived result;
  result.value = compass_search(agent.park_offset, lower, upper, score_of);
  const GraspReach reach = grasp_reach(agent, result.value, object, reference);
  if (score_of(result.value).violations > 0 || reach.to_volume > kGraspReach) {
    std::ostringstream out;
    out << "no carrying configuration was found in which the " << end_effector_phrase(*agent.chain)
        << " reaches object " << object.name << ": the closest one free of self-contact and inside every region "
        << "puts the end-effector's frame origin " << metres(reach.to_volume) << " from the object's collision volume ("
        << metres(reach.to_origin) << " from the object's frame origin at its spot " << point(reach.p_WO) << " in region "
        << reference.name << "); a grasp needs at most " << metres(kGraspReach);
    result.problem = out.str();
  }
  return result;
}

SpotResult derive_spot(const Object& object, const std::vector<const Agent*>& carrying, const std::vector<const Agent*>& to_derive,
                       const std::vector<const Agent*>& parked, const DerivationContext& context) {
  const std::vector<Region>& regions = *context.regions;
  const Region& reference = regions.front();
  double max_radius = 0;
  for (const Region& r : regions) max_radius = std::max(max_radius, r.ball.radius);
  const double z = floor_rest_height(object);
  constexpr double kStep = 0.01;  // m between candidate distances
  const double c = std::sqrt(0.5);
  const Vec3 directions[] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {c, c, 0}, {-c, c, 0}, {-c, -c, 0}, {c, -c, 0}};
  int inside = 0, clear = 0, candidates = 0;
  std::string last_reach_problem;
  Object candidate = object;
  SpotResult result;
  bool exhausted = false;  // kMaxGraspCandidates tried
  for (int step = 0; step * kStep < max_radius && !exhausted; ++step) {
    for (const Vec3& direction : directions) {
      if (step == 0 && direction.x() != 1) continue;  // the centre is one candidate
      ++candidates;
      candidate.spot = step * kStep * direction + Vec3(0, 0, z);
      if (worst_margin(regions, [&](const Region& r) { return object_body(candidate, r); }) < context.epsilon) continue;
      ++inside;
      const std::vector<Ellipsoid> body = object_body(candidate, reference);
      if (std::any_of(parked.begin(), parked.end(), [&](const Agent* a) {
            return body_distance(body, agent_body(*a, a->park_offset, reference)) < std::max(kSpotClearance, context.epsilon);
          }))
        continue;
      if (clear == kMaxGraspCandidates) {
        exhausted = true;
        break;
      }
      ++clear;
      if (std::any_of(carrying.begin(), carrying.end(), [&](const Agent* a) {
            return grasp_reach(*a, a->carry_offset, candidate, reference).to_volume > kGraspReach;
          }))
        continue;
      result.carry_out.clear();
      for (const Agent* a : to_derive) {
        Derived carry = derive_carry(*a, candidate, context);
        if (!carry.problem.empty()) {
          last_reach_problem = "agent " + a->name + ": " + carry.problem;
          break;
        }
        result.carry_out.push_back(std::move(carry.value));
      }
      if (result.carry_out.size() != to_derive.size()) continue;
      result.spot = candidate.spot;
      return result;
    }
  }
  std::ostringstream out;
  out << "no rest position was found: of the " << candidates << " candidates tried on the floor (object frame at z = " << metres(z)
      << ", within " << metres(max_radius) << " of the region centre, nearest first), " << inside
      << " lie in every region with margin epsilon = " << metres(context.epsilon) << ", " << clear << " of those keep "
      << metres(std::max(kSpotClearance, context.epsilon)) << " from every parked agent (at most " << kMaxGraspCandidates
      << " are tried), and none can be grasped by every agent";
  if (!last_reach_problem.empty()) out << " (last try: " << last_reach_problem << ")";
  result.problem = out.str();
  return result;
}

}  // namespace ferry::scenario
