#include "verify/internal/urdf_model.h"

#include <tinyxml2.h>

#include <cmath>
#include <map>
#include <sstream>

#include "common/read_file.h"
#include "common/errors.h"

namespace ferry::verify::internal {

namespace {

using tinyxml2::XMLElement;

struct Reader {
  std::string file;

  [[noreturn]] void fail(const XMLElement* element, const std::string& problem) const {
    throw InputError(file + ": line " + std::to_string(element ? element->GetLineNum() : 0) + ": " + problem);
  }

  Eigen::Vector3d triplet(const XMLElement* element, const char* name, const Eigen::Vector3d& fallback) const {
    const char* text = element ? element->Attribute(name) : nullptr;
    if (!text) return fallback;
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    Eigen::Vector3d v;
    if (!(in >> v.x() >> v.y() >> v.z()) || !v.allFinite())
      fail(element, std::string("attribute ") + name + " = '" + text + "' is not three finite numbers");
    return v;
  }

  double number(const XMLElement* element, const char* name, double fallback) const {
    if (!element || !element->Attribute(name)) return fallback;
    double value = 0;
    if (element->QueryDoubleAttribute(name, &value) != tinyxml2::XML_SUCCESS || !std::isfinite(value))
      fail(element, std::string("attribute ") + name + " = '" + element->Attribute(name) + "' is not a finite number");
    return value;
  }

  std::string name_of(const XMLElement* element, const char* child = nullptr) const {
    const XMLElement* e = child ? element->FirstChildElement(child) : element;
    const char* text = e ? e->Attribute(child ? "link" : "name") : nullptr;
    if (!text) fail(element, child ? std::string("<") + child + " link=…> is missing" : "name is missing");
    return text;
  }

  // <origin xyz rpy>: URDF's fixed-axis roll, pitch, yaw, R = Rz(yaw) Ry(pitch) Rx(roll).
  Pose origin(const XMLElement* parent) const {
    const XMLElement* element = parent->FirstChildElement("origin");
    const Eigen::Vector3d xyz = triplet(element, "xyz", Eigen::Vector3d::Zero());
    const Eigen::Vector3d rpy = triplet(element, "rpy", Eigen::Vector3d::Zero());
    Pose X = Pose::Identity();
    X.translation() = xyz;
    X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    return X;
  }
};

struct XmlJoint {
  const XMLElement* element;
  std::string parent, child;
};

}  // namespace

UrdfModel UrdfModel::read(const std::filesystem::path& path) {
  Reader reader{path.string()};
  const std::string text = read_input_file(path, "model", kMaxTextInputBytes);
  tinyxml2::XMLDocument document;
  if (document.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(reader.file + ": not XML: " + document.ErrorStr());
  const XMLElement* robot = document.FirstChildElement("robot");
  if (!robot) throw InputError(reader.file + ": no <robot> element");

  std::map<std::string, const XMLElement*> link_elements;
  for (const XMLElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link"))
    link_elements[reader.name_of(e)] = e;
  std::map<std::string, std::vector<XmlJoint>> children_of;  // in document order
  std::map<std::string, int> parents_of;
  for (const XMLElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    XmlJoint joint{e, reader.name_of(e, "parent"), reader.name_of(e, "child")};
    if (!link_elements.count(joint.parent) || !link_elements.count(joint.child))
      reader.fail(e, "joint " + reader.name_of(e) + " names a link that does not exist");
    ++parents_of[joint.child];
    children_of[joint.parent].push_back(joint);
  }
  std::string root;
  for (const auto& [name, element] : link_elements) {
    if (parents_of.count(name) && parents_of[name] > 1) reader.fail(element, "link " + name + " has several parent joints");
    if (!parents_of.count(name)) {
      if (!root.empty()) reader.fail(element, "several root links (" + root + ", " + name + ")");
      root = name;
    }
  }
  if (root.empty()) throw InputError(reader.file + ": no root link (the joints form a cycle)");

  UrdfModel model;
  model.name_ = robot->Attribute("name") ? robot->Attribute("name") : path.stem().string();
  // Depth-first from the root, children in document order.
  std::vector<std::pair<std::string, int>> stack{{root, -1}};
  while (!stack.empty()) {
    const auto [link_name, parent_joint] = stack.back();
    stack.pop_back();
    const XMLElement* element = link_elements.at(link_name);
    UrdfLink link;
    link.name = link_name;
    link.parent_joint = parent_joint;
    if (const XMLElement* inertial = element->FirstChildElement("inertial")) {
      const Pose X_LI = reader.origin(inertial);
      link.mass = reader.number(inertial->FirstChildElement("mass"), "value", 0.0);
      if (link.mass < 0) reader.fail(inertial, "negative mass");
      const XMLElement* I = inertial->FirstChildElement("inertia");
      Eigen::Matrix3d I_I;
      I_I << reader.number(I, "ixx", 0), reader.number(I, "ixy", 0), reader.number(I, "ixz", 0),  //
          reader.number(I, "ixy", 0), reader.number(I, "iyy", 0), reader.number(I, "iyz", 0),      //
          reader.number(I, "ixz", 0), reader.number(I, "iyz", 0), reader.number(I, "izz", 0);
      link.p_LCm = X_LI.translation();
      link.I_Cm_L = X_LI.linear() * I_I * X_LI.linear().transpose();  // the inertial frame's axes → link axes
    }
    const int link_index = static_cast<int>(model.links_.size());
    model.links_.push_back(link);
    if (parent_joint >= 0) model.joints_[parent_joint].child_link = link_index;
    if (model.links_.size() > link_elements.size()) throw InputError(reader.file + ": the joints form a cycle");
    const auto children = children_of.find(link_name);
    if (children == children_of.end()) continue;
    for (auto it = children->second.rbegin(); it != children->second.rend(); ++it) {
      const XMLElement* e = it->element;
      UrdfJoint joint;
      joint.name = reader.name_of(e);
      joint.parent_link = link_index;
      joint.X_PJ = reader.origin(e);
      const std::string type = e->Attribute("type") ? e->Attribute("type") : "";
      if (type == "fixed") {
        joint.type = UrdfJoint::Type::kFixed;
      } else if (type == "prismatic" || type == "revolute" || type == "continuous") {
        joint.type = type == "prismatic" ? UrdfJoint::Type::kPrismatic : UrdfJoint::Type::kRevolute;
        const Eigen::Vector3d axis = reader.triplet(e->FirstChildElement("axis"), "xyz", Eigen::Vector3d::UnitX());
        if (!(axis.norm() > 1e-12)) reader.fail(e, "joint " + joint.name + ": zero axis");
        joint.axis_J = axis.normalized();
        const XMLElement* limit = e->FirstChildElement("limit");
        joint.effort = reader.number(limit, "effort", INFINITY);
        joint.velocity = reader.number(limit, "velocity", INFINITY);
        if (type != "continuous") {
          joint.lower = reader.number(limit, "lower", -INFINITY);
          joint.upper = reader.number(limit, "upper", INFINITY);
        }
      } else {
        reader.fail(e, "joint " + joint.name + ": type '" + type + "' is not fixed, prismatic, revolute or continuous");
      }
      model.joints_.push_back(joint);
      stack.emplace_back(it->child, static_cast<int>(model.joints_.size()) - 1);
    }
  }
  if (model.links_.size() != link_elements.size()) throw InputError(reader.file + ": links not connected to the root " + root);
  for (int j = 0; j < static_cast<int>(model.joints_.size()); ++j) {
    if (model.joints_[j].type == UrdfJoint::Type::kFixed) continue;
    model.joints_[j].q_index = model.num_positions_++;
    model.joint_of_position_.push_back(j);
  }
  return model;
}

int UrdfModel::link_index(const std::string& name) const {
  for (std::size_t l = 0; l < links_.size(); ++l)
    if (links_[l].name == name) return static_cast<int>(l);
  return -1;
}

void UrdfModel::link_poses(const Eigen::VectorXd& q, std::vector<Pose>& X_WL, const Pose& X_WR) const {
  FERRY_CHECK(q.size() == num_positions_);
  X_WL.resize(links_.size());
  X_WL[0] = X_WR;
  for (const UrdfJoint& joint : joints_) {
    // X_WC = X_WP · X_PJ · (the joint's motion about or along its axis).
    Pose X_PC = joint.X_PJ;
    if (joint.type == UrdfJoint::Type::kRevolute)
      X_PC.rotate(Eigen::AngleAxisd(q[joint.q_index], joint.axis_J));
    else if (joint.type == UrdfJoint::Type::kPrismatic)
      X_PC.translate(q[joint.q_index] * joint.axis_J);
    X_WL[joint.child_link] = X_WL[joint.parent_link] * X_PC;
  }
}

Eigen::MatrixXd UrdfModel::mass_matrix(const Eigen::VectorXd& q, const std::vector<AttachedInertia>& attached) const {
  std::vector<Pose> X_WL;
  link_poses(q, X_WL);
  const int n = num_positions_;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd Jv(3, n), Jw(3, n);
  auto add = [&](double mass, const Eigen::Vector3d& p_LCm, const Eigen::Matrix3d& I_Cm_L, int link) {
    if (mass == 0 && I_Cm_L.isZero()) return;
    const Eigen::Vector3d p_WCm = X_WL[link] * p_LCm;
    Jv.setZero();
    Jw.setZero();
    // Every movable joint on the path to the root moves the CoM: prismatic along its axis, revolute
    // about it (ω × r).
    for (int j = links_[link].parent_joint; j >= 0; j = links_[joints_[j].parent_link].parent_joint) {
      const UrdfJoint& joint = joints_[j];
      if (joint.type == UrdfJoint::Type::kFixed) continue;
      const Pose& X_WC = X_WL[joint.child_link];
      const Eigen::Vector3d axis_W = X_WC.linear() * joint.axis_J;  // the motion keeps the axis
      if (joint.type == UrdfJoint::Type::kPrismatic) {
        Jv.col(joint.q_index) = axis_W;
      } else {
        Jv.col(joint.q_index) = axis_W.cross(p_WCm - X_WC.translation());
        Jw.col(joint.q_index) = axis_W;
      }
    }
    const Eigen::Matrix3d R = X_WL[link].linear();
    B += mass * Jv.transpose() * Jv + Jw.transpose() * (R * I_Cm_L * R.transpose()) * Jw;
  };
  for (std::size_t l = 0; l < links_.size(); ++l)
    add(links_[l].mass, links_[l].p_LCm, links_[l].I_Cm_L, static_cast<int>(l));
  for (const AttachedInertia& body : attached) add(body.mass, body.p_LCm, body.I_Cm_L, body.link);
  return B;
}

double UrdfModel::kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                 const std::vector<AttachedInertia>& attached, std::vector<Pose>& X_WL) const {
  link_poses(q, X_WL);
  // Spatial velocity of every link frame: ω and the velocity of its origin, in world coordinates.
  const std::size_t n = links_.size();
  std::vector<Eigen::Vector3d> omega(n, Eigen::Vector3d::Zero()), v(n, Eigen::Vector3d::Zero());
  for (const UrdfJoint& joint : joints_) {
    const int p = joint.parent_link, c = joint.child_link;
    const Eigen::Vector3d axis_W = X_WL[c].linear() * joint.axis_J;
    omega[c] = omega[p];
    v[c] = v[p] + omega[p].cross(X_WL[c].translation() - X_WL[p].translation());
    if (joint.type == UrdfJoint::Type::kRevolute) omega[c] += axis_W * qd[joint.q_index];
    if (joint.type == UrdfJoint::Type::kPrismatic) v[c] += axis_W * qd[joint.q_index];
  }
  double kinetic = 0;
  auto add = [&](double mass, const Eigen::Vector3d& p_LCm, const Eigen::Matrix3d& I_Cm_L, int link) {
    const Eigen::Matrix3d& R = X_WL[link].linear();
    const Eigen::Vector3d v_Cm = v[link] + omega[link].cross(R * p_LCm);
    const Eigen::Vector3d w_L = R.transpose() * omega[link];
    kinetic += 0.5 * mass * v_Cm.squaredNorm() + 0.5 * w_L.dot(I_Cm_L * w_L);
  };
  for (std::size_t l = 0; l < n; ++l) add(links_[l].mass, links_[l].p_LCm, links_[l].I_Cm_L, static_cast<int>(l));
  for (const AttachedInertia& body : attached) add(body.mass, body.p_LCm, body.I_Cm_L, body.link);
  return kinetic;
}

}  // namespace ferry::verify::internal
