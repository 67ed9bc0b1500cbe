#include "verify/internal/body_model.h"

#include <cmath>

namespace ferry::verify::internal {

using geometry::Ellipsoid;
using geometry::KinematicChain;
using geometry::Pose;

BodyModel::BodyModel(const scenario::Scenario& scenario) : scenario_(scenario) {
  for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
    agent_first_.push_back(num_elements());
    const KinematicChain& chain = *scenario.agents[i].chain;
    for (const geometry::EllipsoidId& id : chain.ellipsoid_ids()) {
      const Ellipsoid& E_L = chain.links()[id.link].ellipsoids_L[id.index];
      Element element;
      element.agent = static_cast<int>(i);
      element.link = id.link;
      element.index = id.index;
      element.bound_radius = E_L.max_semi_axis();
      element.sphere = E_L.is_sphere();
      element.levers = levers_to_link(static_cast<int>(i), id.link, E_L.center().norm() + E_L.max_semi_axis());
      elements_.push_back(element);
      reference_.push_back(E_L);
    }
  }
  agent_first_.push_back(num_elements());
  for (std::size_t j = 0; j < scenario.objects.size(); ++j) {
    object_first_.push_back(num_elements());
    const KinematicChain& chain = *scenario.objects[j].chain;
    // An object is one rigid body: every link is posed from X_WO with the chain at its zero q.
    const std::vector<Pose> X_OL = chain.link_poses(Eigen::VectorXd::Zero(chain.num_positions()));
    for (const geometry::EllipsoidId& id : chain.ellipsoid_ids()) {
      const Ellipsoid& E_L = chain.links()[id.link].ellipsoids_L[id.index];
      const Ellipsoid E_O = E_L.transformed(X_OL[id.link]);
      Element element;
      element.object = static_cast<int>(j);
      element.link = id.link;
      element.index = id.index;
      element.bound_radius = E_L.max_semi_axis();
      element.sphere = E_L.is_sphere();
      element.reach_from_origin = E_O.center().norm() + E_O.max_semi_axis();
      elements_.push_back(element);
      reference_.push_back(E_L);
    }
  }
  object_first_.push_back(num_elements());
}

std::vector<LeverTerm> BodyModel::levers_to_link(int agent, int link, double tail) const {
  const KinematicChain& chain = *scenario_.agents[agent].chain;
  // Joints from the root down to `link`.
  std::vector<const geometry::Joint*> path;
  for (int l = link; chain.links()[l].parent_joint >= 0;) {
    const geometry::Joint& joint = chain.joints()[chain.links()[l].parent_joint];
    path.insert(path.begin(), &joint);
    l = joint.parent_link;
  }
  std::vector<LeverTerm> levers;
  for (std::size_t a = 0; a < path.size(); ++a) {
    if (path[a]->type == geometry::JointType::kFixed) continue;
    LeverTerm term;
    term.q_index = path[a]->q_index;
    if (path[a]->type == geometry::JointType::kPrismatic) {
      term.fixed = 1.0;  // a unit axis: every point moves exactly |Δq|
    } else {
      // |p − o_a| ≤ Σ_{b>a} |offset of joint b| + Σ prismatic |q_b| + |c_L| + a_max, for every q:
      // rotations keep lengths, so the bound is the sum of the lengths along the chain.
      term.fixed = tail;
      for (std::size_t b = a + 1; b < path.size(); ++b) {
        term.fixed += path[b]->X_PJ.translation().norm();
        if (path[b]->type == geometry::JointType::kPrismatic) term.prismatic_below.push_back(path[b]->q_index);
      }
    }
    levers.push_back(term);
  }
  return levers;
}

void BodyModel::pose_links(int first, const KinematicChain& chain, const std::vector<Pose>& X_WL,
                           std::vector<PosedEllipsoid>& out) const {
  // Elements of a body follow the chain's ellipsoid_ids() order (links in order, ellipsoids in link order).
  int e = first;
  for (std::size_t l = 0; l < chain.links().size(); ++l) {
    for (const Ellipsoid& E_L : chain.links()[l].ellipsoids_L) {
      out[e].center = X_WL[l] * E_L.center();
      out[e].rotation = X_WL[l].linear() * E_L.rotation();
      ++e;
    }
  }
}

void BodyModel::pose_agent(int i, const Eigen::VectorXd& q, std::vector<PosedEllipsoid>& out) const {
  const KinematicChain& chain = *scenario_.agents[i].chain;
  pose_links(agent_first_[i], chain, chain.link_poses(q), out);
}

void BodyModel::pose_object(int j, const Pose& X_WO, std::vector<PosedEllipsoid>& out) const {
  const KinematicChain& chain = *scenario_.objects[j].chain;
  pose_links(object_first_[j], chain, chain.link_poses(Eigen::VectorXd::Zero(chain.num_positions()), X_WO), out);
}

Ellipsoid BodyModel::ellipsoid(int e, const PosedEllipsoid& pose) const {
  return Ellipsoid(pose.center, pose.rotation, reference_[e].semi_axes());
}

Pose BodyModel::end_effector_pose(int i, const Eigen::VectorXd& q) const {
  const KinematicChain& chain = *scenario_.agents[i].chain;
  return chain.link_poses(q)[chain.end_effector_link()];
}

std::vector<LeverTerm> BodyModel::carried_levers(int agent, double reach) const {
  return levers_to_link(agent, scenario_.agents[agent].chain->end_effector_link(), reach);
}

double element_displacement_bound(const std::vector<LeverTerm>& levers, const Eigen::VectorXd& q_anchor,
                                  const Eigen::VectorXd& deviation) {
  // Moving the coordinates one at a time from q_anchor to q, coordinate j moves every point by at most
  // lever_j |Δq_j| (an arc of radius ≤ lever_j, or a unit-axis translation); the sum bounds the total.
  double bound = 0;
  for (const LeverTerm& term : levers) {
    double lever = term.fixed;
    for (int p : term.prismatic_below) lever += std::abs(q_anchor[p]) + deviation[p];
    bound += lever * deviation[term.q_index];
  }
  return bound;
}

}  // namespace ferry::verify::internal
