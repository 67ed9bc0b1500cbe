#include "verify/internal/body_model.h"

#include <cmath>
#include <map>

#include "common/errors.h"

namespace ferry::verify::internal {

using geometry::Ellipsoid;
using geometry::KinematicChain;
using geometry::Pose;

namespace {

// One UrdfModel per distinct file (agents usually share one).
std::shared_ptr<const UrdfModel> model_of(const std::filesystem::path& path,
                                          std::map<std::filesystem::path, std::shared_ptr<const UrdfModel>>& cache) {
  auto& model = cache[path];
  if (!model) model = std::make_shared<const UrdfModel>(UrdfModel::read(path));
  return model;
}

int model_link_of(const UrdfModel& model, const KinematicChain& chain, int link) {
  const int index = model.link_index(chain.links()[link].name);
  require_input(index >= 0, chain.source().string() + ": link " + chain.links()[link].name + " not found by the verifier's URDF reader");
  return index;
}

}  // namespace

BodyModel::BodyModel(const scenario::Scenario& scenario) {
  std::map<std::filesystem::path, std::shared_ptr<const UrdfModel>> cache;
  for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
    agent_first_.push_back(num_elements());
    const KinematicChain& chain = *scenario.agents[i].chain;
    agent_models_.push_back(model_of(chain.source(), cache));
    const UrdfModel& model = *agent_models_.back();
    require_input(model.num_positions() == chain.num_positions(),
                  chain.source().string() + ": the verifier's URDF reader finds " + std::to_string(model.num_positions()) +
                      " coordinates, the scenario's model " + std::to_string(chain.num_positions()));
    end_effector_.push_back(model_link_of(model, chain, chain.end_effector_link()));
    // The links joined to the end-effector's link by fixed joints only, found by walking both ways.
    std::vector<char> rigid(model.links().size(), 0);
    rigid[end_effector_.back()] = 1;
    for (bool grew = true; grew;) {
      grew = false;
      for (const UrdfJoint& joint : model.joints()) {
        if (joint.type != UrdfJoint::Type::kFixed || rigid[joint.parent_link] == rigid[joint.child_link]) continue;
        rigid[joint.parent_link] = rigid[joint.child_link] = 1;
        grew = true;
      }
    }
    end_effector_body_.push_back(rigid);
    for (const geometry::EllipsoidId& id : chain.ellipsoid_ids()) {
      const Ellipsoid& E_L = chain.links()[id.link].ellipsoids_L[id.index];
      Element element;
      element.agent = static_cast<int>(i);
      element.link = id.link;
      element.model_link = model_link_of(model, chain, id.link);
      element.index = id.index;
      element.bound_radius = E_L.max_semi_axis();
      element.sphere = E_L.is_sphere();
      element.levers = levers_to_link(static_cast<int>(i), element.model_link, E_L.center().norm() + E_L.max_semi_axis());
      elements_.push_back(element);
      reference_.push_back(E_L);
    }
  }
  agent_first_.push_back(num_elements());
  for (std::size_t j = 0; j < scenario.objects.size(); ++j) {
    object_first_.push_back(num_elements());
    const KinematicChain& chain = *scenario.objects[j].chain;
    object_models_.push_back(model_of(chain.source(), cache));
    const UrdfModel& model = *object_models_.back();
    // An object is one rigid body: every link is posed from X_WO with the chain at its zero q.
    std::vector<Pose> X_OL;
    model.link_poses(Eigen::VectorXd::Zero(model.num_positions()), X_OL);
    for (const geometry::EllipsoidId& id : chain.ellipsoid_ids()) {
      const Ellipsoid& E_L = chain.links()[id.link].ellipsoids_L[id.index];
      Element element;
      element.object = static_cast<int>(j);
      element.link = id.link;
      element.model_link = model_link_of(model, chain, id.link);
      element.index = id.index;
      element.bound_radius = E_L.max_semi_axis();
      element.sphere = E_L.is_sphere();
      element.reach_from_origin = (X_OL[element.model_link] * E_L.center()).norm() + E_L.max_semi_axis();
      elements_.push_back(element);
      reference_.push_back(E_L);
    }
  }
  object_first_.push_back(num_elements());
}

std::vector<LeverTerm> BodyModel::levers_to_link(int agent, int model_link, double tail) const {
  const UrdfModel& model = *agent_models_[agent];
  // Joints from the root down to `model_link`.
  std::vector<const UrdfJoint*> path;
  for (int l = model_link; model.links()[l].parent_joint >= 0;) {
    const UrdfJoint& joint = model.joints()[model.links()[l].parent_joint];
    path.insert(path.begin(), &joint);
    l = joint.parent_link;
  }
  std::vector<LeverTerm> levers;
  for (std::size_t a = 0; a < path.size(); ++a) {
    if (path[a]->type == UrdfJoint::Type::kFixed) continue;
    LeverTerm term;
    term.q_index = path[a]->q_index;
    if (path[a]->type == UrdfJoint::Type::kPrismatic) {
      term.fixed = 1.0;  // a unit axis: every point moves exactly |Δq|
    } else {
      // |p − o_a| ≤ Σ_{b>a} |offset of joint b| + Σ prismatic |q_b| + |c_L| + a_max, for every q:
      // rotations keep lengths, so the bound is the sum of the lengths along the chain.
      term.fixed = tail;
      for (std::size_t b = a + 1; b < path.size(); ++b) {
        term.fixed += path[b]->X_PJ.translation().norm();
        if (path[b]->type == UrdfJoint::Type::kPrismatic) term.prismatic_below.push_back(path[b]->q_index);
      }
    }
    levers.push_back(term);
  }
  return levers;
}

void BodyModel::pose_elements(int first, int last, const std::vector<Pose>& X_WL, std::vector<PosedEllipsoid>& out) const {
  for (int e = first; e < last; ++e) {
    const Pose& X = X_WL[elements_[e].model_link];
    out[e].center = X * reference_[e].center();
    out[e].rotation = X.linear() * reference_[e].rotation();
  }
}

void BodyModel::pose_agent(int i, const Eigen::VectorXd& q, std::vector<PosedEllipsoid>& out) const {
  agent_models_[i]->link_poses(q, X_WL_);
  pose_elements(agent_first_[i], agent_first_[i + 1], X_WL_, out);
}

void BodyModel::pose_object(int j, const Pose& X_WO, std::vector<PosedEllipsoid>& out) const {
  const UrdfModel& model = *object_models_[j];
  model.link_poses(Eigen::VectorXd::Zero(model.num_positions()), X_WL_, X_WO);
  pose_elements(object_first_[j], object_first_[j + 1], X_WL_, out);
}

bool BodyModel::self_pair_checked(int a, int b) const {
  const Element &A = elements_[a], &B = elements_[b];
  if (A.agent < 0 || A.agent != B.agent || A.model_link == B.model_link) return false;
  const std::vector<UrdfLink>& links = agent_models_[A.agent]->links();
  const std::vector<UrdfJoint>& joints = agent_models_[A.agent]->joints();
  auto child_of = [&](int child, int parent) {
    const int j = links[child].parent_joint;
    return j >= 0 && joints[j].parent_link == parent;
  };
  return !child_of(A.model_link, B.model_link) && !child_of(B.model_link, A.model_link);
}

bool BodyModel::carried_pair_checked(int agent_element) const {
  const Element& element = elements_[agent_element];
  return !end_effector_body_[element.agent][element.model_link];
}

Ellipsoid BodyModel::ellipsoid(int e, const PosedEllipsoid& pose) const {
  return Ellipsoid(pose.center, pose.rotation, reference_[e].semi_axes());
}

Pose BodyModel::end_effector_pose(int i, const Eigen::VectorXd& q) const {
  agent_models_[i]->link_poses(q, X_WL_);
  return X_WL_[end_effector_[i]];
}

double BodyModel::kinetic_energy(int i, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int held, const Pose& X_WO) const {
  return agent_models_[i]->kinetic_energy(q, qd, held_inertia(i, q, held, X_WO), X_WL_);
}

std::vector<AttachedInertia> BodyModel::held_inertia(int i, const Eigen::VectorXd& q, int held, const Pose& X_WO) const {
  std::vector<AttachedInertia> attached;
  if (held >= 0) {
    const UrdfModel& object = *object_models_[held];
    std::vector<Pose> X_OL;
    object.link_poses(Eigen::VectorXd::Zero(object.num_positions()), X_OL);
    const Pose X_EO = end_effector_pose(i, q).inverse() * X_WO;
    for (std::size_t l = 0; l < object.links().size(); ++l) {
      const UrdfLink& link = object.links()[l];
      const Pose X_EL = X_EO * X_OL[l];
      attached.push_back({end_effector_[i], link.mass, X_EL * link.p_LCm, X_EL.linear() * link.I_Cm_L * X_EL.linear().transpose()});
    }
  }
  return attached;
}

std::vector<LeverTerm> BodyModel::carried_levers(int agent, double reach) const {
  return levers_to_link(agent, end_effector_[agent], reach);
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
