#pragma once
// Self-contact of one agent (Sec. 3: the rigid links of an agent are bodies that must stay disjoint):
// which pairs of its ellipsoids may never touch, and whether a configuration keeps them apart. `check`
// refuses parking and carrying configurations that the verifier would flag.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "geometry/ellipsoid.h"
#include "geometry/kinematic_chain.h"

namespace ferry::scenario {

/// Per link of `chain`: whether it is rigid with the end-effector link (the link itself and the links
/// joined to it through fixed joints only), where a grasp holds an object.
std::vector<bool> links_rigid_with_end_effector(const geometry::KinematicChain& chain);

/// Pairs of ellipsoids of a chain (indices in `ellipsoid_ids()` order) that must not touch: on links
/// that are neither the same nor parent and child across one joint (links that share a joint touch
/// there by design). This is the verifier's rule (docs/verification.md, "Self-contact"), stricter
/// than the controller's, which also lets links rigidly fixed to a neighbour touch. With
/// `carried_count` extra bodies attached to the end-effector (a held object's ellipsoids, indices
/// num_ellipsoids() …), those are paired with every chain ellipsoid on a link not rigidly fixed (by
/// fixed joints) to the end-effector link, where the grasp is made.
std::vector<std::pair<int, int>> self_contact_pairs(const geometry::KinematicChain& chain, int carried_count);

/// "" when the chain at q, holding `carried` (world-frame ellipsoids of a held object, may be empty,
/// named `carried_name`), has no self-contact pair touching; else which two bodies touch, e.g.
/// "link 'arm' touches link 'base'".
std::string self_contact(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                         const std::vector<geometry::Ellipsoid>& carried = {}, const std::string& carried_name = "");

}  // namespace ferry::scenario
