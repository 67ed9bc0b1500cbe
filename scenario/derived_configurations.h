#pragma once
// The configurations of Assumption 1 that a scenario may leave out: an agent's parking configuration
// `park`, an object's rest position `spot`, and an agent's carrying configuration `carry` (docs/scenario.md,
// "Derived configurations", states the procedures). Each is found by a deterministic compass search
// over the region-relative coordinates, so the same scenario always derives the same numbers; what
// is derived is then checked by exactly the rules a given value must pass.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "scenario/scenario.h"

namespace ferry::scenario {

/// A grasp needs the end-effector at the object: its frame origin within this distance (m) of the
/// object's collision volume in the carrying configuration (what a gripper can close on).
inline constexpr double kGraspReach = 0.02;

/// "end-effector link 'ee'", saying when the link was not named by `<ferry_end_effector>` but taken
/// as the URDF's last leaf link.
std::string end_effector_phrase(const geometry::KinematicChain& chain);

/// Where an agent's end-effector stands relative to an object resting at its spot in `region`, with
/// the agent in configuration offset `carry_offset` (relative to the region centre).
struct GraspReach {
  geometry::Vec3 p_WE = geometry::Vec3::Zero();  ///< end-effector frame origin (m, world)
  geometry::Vec3 p_WO = geometry::Vec3::Zero();  ///< object frame origin, the grasp point (m, world)
  double to_volume = 0;  ///< distance from p_WE to the object's collision volume, 0 inside (m)
  double to_origin = 0;  ///< distance from p_WE to p_WO (m)
};
GraspReach grasp_reach(const Agent& agent, const Eigen::VectorXd& carry_offset, const Object& object, const Region& region);

/// The height (m) at which the object's frame sits when its lowest `<visual>` box corner rests on the
/// floor z = 0 (the simulation's ground contact uses those boxes).
double floor_rest_height(const Object& object);

/// What the derivations need to know besides the body being derived.
struct DerivationContext {
  const std::vector<Region>* regions = nullptr;
  double epsilon = 0.01;  ///< the margin ε of Defs. 1–2 (m)
};

/// A derived value, or why none was found (`problem` non-empty, then `value` is the best attempt).
struct Derived {
  Eigen::VectorXd value;
  std::string problem;
};

/// Parking configuration offset: the base joints start at the region centre and the search maximizes
/// the smallest containment margin over all regions, keeping the agent free of self-contact and of
/// every object in `placed` (objects whose spots are known) at their spots; within joint limits in
/// every region. Fails when the best margin is below ε.
Derived derive_park(const Agent& agent, const std::vector<const Object*>& placed, const DerivationContext& context);

/// Carrying configuration offset for holding `object` at its spot: from the parking configuration the
/// search minimizes the distance from the end-effector frame origin to the object's frame origin,
/// keeping joint limits, containment with margin 2ε in every region and no self-contact (the object,
/// held, may touch only the end-effector's rigid group). Fails when the end-effector ends farther
/// than kGraspReach from the object's collision volume.
Derived derive_carry(const Agent& agent, const Object& object, const DerivationContext& context);

/// The object's spot, [dx, dy, z]: z = floor_rest_height(object); (dx, dy) is the first candidate, in
/// order of distance from the region centre (steps of 1 cm; at each distance the directions +x, +y,
/// −x, −y, then the diagonals), at which the object lies in every region with margin ε, keeps 0.1 m
/// (or ε if larger) from every agent parked there, and every agent can grasp it: agents in `carrying` by their carrying
/// configuration (kGraspReach), the others by derive_carry, whose results are written to `carry_out`
/// (one entry per agent of `to_derive`, in order).
struct SpotResult {
  geometry::Vec3 spot = geometry::Vec3::Zero();
  std::vector<Eigen::VectorXd> carry_out;
  std::string problem;
};
SpotResult derive_spot(const Object& object, const std::vector<const Agent*>& carrying, const std::vector<const Agent*>& to_derive,
                       const std::vector<const Agent*>& parked, const DerivationContext& context);

}  // namespace ferry::scenario
