#include "scenario/self_contact.h"

#include "geometry/pair_queries.h"

namespace ferry::scenario {

std::vector<bool> links_rigid_with_end_effector(const geometry::KinematicChain& chain) {
  // It, and every link joined to one of them by a fixed joint (grown until no link is added).
  std::vector<bool> rigid(chain.links().size(), false);
  rigid[chain.end_effector_link()] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (const geometry::Joint& joint : chain.joints()) {
      if (joint.type != geometry::JointType::kFixed || rigid[joint.parent_link] == rigid[joint.child_link]) continue;
      rigid[joint.parent_link] = rigid[joint.child_link] = true;
      grew = true;
    }
  }
  return rigid;
}

std::vector<std::pair<int, int>> self_contact_pairs(const geometry::KinematicChain& chain, int carried_count) {
  const std::vector<geometry::Link>& links = chain.links();
  const std::vector<geometry::Joint>& joints = chain.joints();
  const auto child_of = [&](int child, int parent) {
    const int j = links[child].parent_joint;
    return j >= 0 && joints[j].parent_link == parent;
  };
  const std::vector<bool> rigid_with_ee = links_rigid_with_end_effector(chain);
  const std::vector<geometry::EllipsoidId> ids = chain.ellipsoid_ids();
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t a = 0; a < ids.size(); ++a)
    for (std::size_t b = a + 1; b < ids.size(); ++b)
      if (ids[a].link != ids[b].link && !child_of(ids[a].link, ids[b].link) && !child_of(ids[b].link, ids[a].link))
        pairs.push_back({static_cast<int>(a), static_cast<int>(b)});
  for (int c = 0; c < carried_count; ++c)
    for (std::size_t a = 0; a < ids.size(); ++a)
      if (!rigid_with_ee[ids[a].link]) pairs.push_back({static_cast<int>(a), static_cast<int>(ids.size()) + c});
  return pairs;
}

std::string self_contact(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                         const std::vector<geometry::Ellipsoid>& carried, const std::string& carried_name) {
  std::vector<geometry::Ellipsoid> bodies = chain.posed_ellipsoids(chain.link_poses(q));
  const std::vector<geometry::EllipsoidId> ids = chain.ellipsoid_ids();
  bodies.insert(bodies.end(), carried.begin(), carried.end());
  const auto name_of = [&](int e) {
    return e < static_cast<int>(ids.size()) ? "link '" + chain.links()[ids[e].link].name + "'" : "object " + carried_name;
  };
  for (const auto& [a, b] : self_contact_pairs(chain, static_cast<int>(carried.size())))
    if (!geometry::separated(bodies[a], bodies[b])) return name_of(b) + " touches " + name_of(a);
  return "";
}

}  // namespace ferry::scenario
