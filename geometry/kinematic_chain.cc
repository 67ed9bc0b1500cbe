#include "geometry/kinematic_chain.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

#include "common/echoed.h"
#include "common/read_file.h"
#include "common/errors.h"
#include "geometry/fit.h"
#include "geometry/mesh.h"

namespace ferry::geometry {
namespace {

constexpr double kUnlimited = 1e300;  // the header's "infinite" joint limit

// Where a problem is: "file:line: element 'name'".
struct Place {
  std::string file;
  int line = 0;
  std::string element;

  std::string text() const {
    std::ostringstream out;
    out << file;
    if (line > 0) out << ":" << line;
    if (!element.empty()) out << ": " << element;
    return out.str();
  }
  [[noreturn]] void fail(const std::string& problem) const { throw InputError(text() + ": " + problem); }
  void require(bool condition, const std::string& problem) const {
    if (!condition) fail(problem);
  }
};

std::string in_quotes(const std::string& s) { return "'" + echoed(s) + "'"; }

std::string attribute_or_empty(const tinyxml2::XMLElement& element, const char* name) {
  const char* value = element.Attribute(name);
  return value ? value : "";
}

// Three finite numbers separated by white space, e.g. xyz="0 0 0.15".
Vec3 parse_triplet(const std::string& text, const Place& where, const std::string& attribute) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    if (!(in >> v[i]) || !std::isfinite(v[i])) {
      where.fail("attribute " + attribute + " must be three finite numbers (got " + in_quotes(text) + ")");
    }
  }
  std::string rest;
  if (in >> rest) where.fail("attribute " + attribute + " must be three finite numbers (got " + in_quotes(text) + ")");
  return v;
}

Pose to_pose(const urdf::Pose& pose) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(pose.position.x, pose.position.y, pose.position.z);
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

// What the Ferry loader reads from the XML itself, before urdfdom: document order, line numbers, the
// tree structure (checked here so that messages name lines) and the Ferry extension elements.
struct XmlJoint {
  std::string name, type, parent, child;
  int line = 0;
};
struct XmlLink {
  std::string name;
  int line = 0;
  std::vector<Ellipsoid> ferry_ellipsoids_L;
};
struct XmlModel {
  std::vector<XmlLink> links;   // document order
  std::vector<XmlJoint> joints;  // document order
  std::string end_effector;     // from <ferry_end_effector>, may be empty
  int end_effector_line = 0;
};

Ellipsoid parse_ferry_ellipsoid(const tinyxml2::XMLElement& element, const Place& where) {
  const std::string radii_text = attribute_or_empty(element, "radii");
  where.require(!radii_text.empty(), "attribute radii=\"a b c\" is required (semi-axes in m)");
  const Vec3 radii = parse_triplet(radii_text, where, "radii");
  where.require((radii.array() > 0).all(), "radii must be > 0 (got " + in_quotes(radii_text) + ")");
  const std::string xyz = attribute_or_empty(element, "xyz");
  const std::string rpy = attribute_or_empty(element, "rpy");
  const Vec3 centre = xyz.empty() ? Vec3::Zero() : parse_triplet(xyz, where, "xyz");
  const Vec3 angles = rpy.empty() ? Vec3::Zero() : parse_triplet(rpy, where, "rpy");
  return Ellipsoid(centre, rotation_from_rpy(angles), radii);
}

XmlModel read_xml_model(const std::string& text, const std::string& file) {
  tinyxml2::XMLDocument document;
  if (document.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    Place{file, document.ErrorLineNum(), ""}.fail(std::string("not well-formed XML: ") + document.ErrorStr());
  }
  // urdfdom's own XML reader does not know document type declarations and reports a DOCTYPE as "Could
  // not find the 'robot' element"; a URDF needs none, so it is refused here, with its line.
  for (const tinyxml2::XMLNode* node = document.FirstChild(); node; node = node->NextSibling()) {
    const tinyxml2::XMLUnknown* unknown = node->ToUnknown();
    if (unknown != nullptr && std::string(unknown->Value()).rfind("DOCTYPE", 0) == 0)
      Place{file, node->GetLineNum(), ""}.fail("a <!DOCTYPE …> declaration is not supported in a URDF; remove it");
  }
  const tinyxml2::XMLElement* robot = document.FirstChildElement("robot");
  Place{file, 0, ""}.require(robot != nullptr, "no <robot> element: not a URDF file");

  XmlModel model;
  std::map<std::string, int> link_lines, joint_lines;
  for (const tinyxml2::XMLElement* element = robot->FirstChildElement(); element;
       element = element->NextSiblingElement()) {
    const std::string tag = element->Name();
    const std::string name = attribute_or_empty(*element, "name");
    const Place where{file, element->GetLineNum(), "<" + tag + " name=" + in_quotes(name) + ">"};
    if (tag == "link") {
      where.require(!name.empty(), "a link needs a name");
      const auto [first, inserted] = link_lines.emplace(name, where.line);
      where.require(inserted, "duplicate link name (first at line " + std::to_string(first->second) + ")");
      XmlLink link{name, where.line, {}};
      for (const tinyxml2::XMLElement* child = element->FirstChildElement("ferry_ellipsoid"); child;
           child = child->NextSiblingElement("ferry_ellipsoid")) {
        const Place child_place{file, child->GetLineNum(), "<ferry_ellipsoid> of link " + in_quotes(name)};
        link.ferry_ellipsoids_L.push_back(parse_ferry_ellipsoid(*child, child_place));
      }
      model.links.push_back(std::move(link));
    } else if (tag == "joint") {
      where.require(!name.empty(), "a joint needs a name");
      const auto [first, inserted] = joint_lines.emplace(name, where.line);
      where.require(inserted, "duplicate joint name (first at line " + std::to_string(first->second) + ")");
      XmlJoint joint{name, attribute_or_empty(*element, "type"), "", "", where.line};
      const tinyxml2::XMLElement* parent = element->FirstChildElement("parent");
      const tinyxml2::XMLElement* child = element->FirstChildElement("child");
      where.require(parent && child, "a joint needs <parent link=…/> and <child link=…/>");
      joint.parent = attribute_or_empty(*parent, "link");
      joint.child = attribute_or_empty(*child, "link");
      model.joints.push_back(std::move(joint));
    } else if (tag == "ferry_end_effector") {
      const Place ee_place{file, element->GetLineNum(), "<ferry_end_effector>"};
      ee_place.require(model.end_effector.empty(), "given twice (first at line " +
                                                       std::to_string(model.end_effector_line) + ")");
      model.end_effector = attribute_or_empty(*element, "link");
      model.end_effector_line = ee_place.line;
      ee_place.require(!model.end_effector.empty(), "attribute link=\"…\" is required");
    }
  }
  Place{file, 0, ""}.require(!model.links.empty(), "the robot has no links");

  for (const XmlJoint& joint : model.joints) {
    const Place where{file, joint.line, "joint " + in_quotes(joint.name)};
    if (joint.type == "planar" || joint.type == "floating") {
      where.fail("type " + in_quotes(joint.type) +
                 " is not supported (use fixed, prismatic, revolute or continuous; model a planar base as "
                 "two prismatic joints and a revolute one)");
    }
    where.require(joint.type == "fixed" || joint.type == "prismatic" || joint.type == "revolute" ||
                      joint.type == "continuous",
                  "unknown type " + in_quotes(joint.type) + " (use fixed, prismatic, revolute or continuous)");
    where.require(link_lines.count(joint.parent) == 1, "parent link " + in_quotes(joint.parent) + " does not exist");
    where.require(link_lines.count(joint.child) == 1, "child link " + in_quotes(joint.child) + " does not exist");
    where.require(joint.parent != joint.child, "joins link " + in_quotes(joint.parent) + " to itself");
  }
  if (!model.end_effector.empty()) {
    Place{file, model.end_effector_line, "<ferry_end_effector>"}.require(
        link_lines.count(model.end_effector) == 1, "link " + in_quotes(model.end_effector) + " does not exist");
  }
  return model;
}

// The joints must form one tree: each link has at most one parent joint, exactly one link (the root) has
// none, and every link is reached from the root. Checked on the XML so that messages name lines.
struct Tree {
  const XmlLink* root = nullptr;
  std::map<std::string, std::vector<const XmlJoint*>> child_joints_of;  // document order
};

Tree check_tree(const XmlModel& xml, const std::string& file) {
  Tree tree;
  std::map<std::string, const XmlJoint*> parent_joint_of;
  for (const XmlJoint& joint : xml.joints) {
    const auto [existing, inserted] = parent_joint_of.emplace(joint.child, &joint);
    Place{file, joint.line, "joint " + in_quotes(joint.name)}.require(
        inserted, "link " + in_quotes(joint.child) + " already has parent joint " + in_quotes(existing->second->name) +
                      " (a URDF must be a tree)");
    tree.child_joints_of[joint.parent].push_back(&joint);
  }
  std::vector<const XmlLink*> roots;
  for (const XmlLink& link : xml.links) {
    if (parent_joint_of.count(link.name) == 0) roots.push_back(&link);
  }
  if (roots.empty()) Place{file, 0, ""}.fail("no root link: every link has a parent joint, so the joints form a cycle");
  if (roots.size() > 1) {
    std::string names;
    for (const XmlLink* root : roots) names += (names.empty() ? "" : ", ") + in_quotes(root->name);
    Place{file, roots[1]->line, "link " + in_quotes(roots[1]->name)}.fail(
        "several root links (" + names + "): the links must form one connected tree");
  }
  tree.root = roots.front();
  // With one root and at most one parent per link, a link not reached from the root lies on a cycle.
  std::map<std::string, bool> reached{{tree.root->name, true}};
  std::vector<std::string> frontier{tree.root->name};
  while (!frontier.empty()) {
    const std::string name = frontier.back();
    frontier.pop_back();
    const auto children = tree.child_joints_of.find(name);
    if (children == tree.child_joints_of.end()) continue;
    for (const XmlJoint* joint : children->second) {
      if (!reached[joint->child]) {
        reached[joint->child] = true;
        frontier.push_back(joint->child);
      }
    }
  }
  for (const XmlLink& link : xml.links) {
    Place{file, link.line, "link " + in_quotes(link.name)}.require(
        reached[link.name], "not connected to the root link " + in_quotes(tree.root->name) + " (its joints form a cycle)");
  }
  return tree;
}

// Collects urdfdom's error messages so that they go into the InputError instead of stderr. urdfdom
// sometimes logs an error and still returns a model (a mass "nan" becomes a link without inertia), so
// any error message rejects the file.
class ErrorCollector : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_ += (errors_.empty() ? "" : "; ") + text;
  }
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& text, const std::string& file) {
  // console_bridge's output handler is process-wide: one parse at a time.
  static std::mutex parse_mutex;
  std::lock_guard<std::mutex> lock(parse_mutex);
  ErrorCollector collector;
  console_bridge::useOutputHandler(&collector);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& error) {
    console_bridge::restorePreviousOutputHandler();
    throw InputError(file + ": invalid URDF: " + error.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model || !collector.errors().empty()) throw InputError(file + ": invalid URDF: " + collector.errors());
  return model;
}

std::filesystem::path resolve_mesh(const std::string& filename, const std::filesystem::path& urdf_folder,
                                   const Place& where) {
  where.require(filename.rfind("package://", 0) != 0,
                "mesh " + in_quotes(filename) +
                    " uses package://, which needs a ROS package path; give a path relative to the URDF file");
  std::string local = filename;
  if (local.rfind("file://", 0) == 0) local = local.substr(7);
  std::filesystem::path path(local);
  if (path.is_relative()) path = urdf_folder / path;
  // A model reads only its own files: a mesh outside the URDF's folder tree (an absolute path, '..',
  // a symbolic link leading out) is refused, so that a downloaded model cannot make Ferry read, say,
  // /etc/shadow.
  std::error_code error;
  const std::filesystem::path folder = std::filesystem::weakly_canonical(urdf_folder, error);
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
  const bool inside = !error && std::mismatch(folder.begin(), folder.end(), resolved.begin(), resolved.end()).first == folder.end();
  where.require(inside, "mesh " + in_quotes(filename) + " lies outside the URDF's folder " + folder.string() +
                            " (meshes must be in that folder or below it)");
  const std::string problem = input_file_problem(path, kMaxMeshFileBytes);
  where.require(problem.empty(), "mesh file " + path.string() + ": " + problem);
  return path;
}

// Collision geometry → enclosing ellipsoids in the link frame (Sec. 3: bodies are unions of ellipsoids).
// Box and cylinder use their minimum-volume enclosing ellipsoids, which by symmetry are axis-aligned and
// scale the half-extents by √3 (box) or the radius by √(3/2) and the half-length by √3 (cylinder).
void add_collision_ellipsoids(const urdf::Collision& collision, const std::filesystem::path& urdf_folder,
                              const Place& where, std::vector<Ellipsoid>& ellipsoids_L) {
  where.require(collision.geometry != nullptr, "a <collision> without <geometry>");
  const Pose X_LC = to_pose(collision.origin);
  const urdf::Geometry& geometry = *collision.geometry;
  switch (geometry.type) {
    case urdf::Geometry::SPHERE: {
      const double r = static_cast<const urdf::Sphere&>(geometry).radius;
      where.require(std::isfinite(r) && r > 0, "sphere radius must be > 0 (got " + full_precision(r) + ")");
      ellipsoids_L.push_back(Ellipsoid(X_LC.translation(), X_LC.linear(), Vec3::Constant(r)));
      return;
    }
    case urdf::Geometry::BOX: {
      const urdf::Vector3& size = static_cast<const urdf::Box&>(geometry).dim;
      const Vec3 half(size.x / 2, size.y / 2, size.z / 2);
      where.require(half.allFinite() && (half.array() > 0).all(), "box size must be > 0");
      ellipsoids_L.push_back(Ellipsoid(X_LC.translation(), X_LC.linear(), std::sqrt(3.0) * half));
      return;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      where.require(std::isfinite(cylinder.radius) && cylinder.radius > 0 && std::isfinite(cylinder.length) &&
                        cylinder.length > 0,
                    "cylinder radius and length must be > 0");
      const double radial = cylinder.radius * std::sqrt(1.5);
      ellipsoids_L.push_back(Ellipsoid(X_LC.translation(), X_LC.linear(),
                                       Vec3(radial, radial, cylinder.length / 2 * std::sqrt(3.0))));
      return;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      const std::filesystem::path path = resolve_mesh(mesh.filename, urdf_folder, where);
      const Vec3 scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      // One MVEE per mesh (K = 1, exact union volume); <ferry_ellipsoid> elements give finer coverings,
      // e.g. from `ferry fit MESH --ellipsoids K`.
      const MeshFit fit = fit_mesh(load_mesh(path, scale), FitOptions{}, where.text() + ": collision mesh " + path.string());
      for (const FittedEllipsoid& fitted : fit.ellipsoids) ellipsoids_L.push_back(fitted.ellipsoid.transformed(X_LC));
      return;
    }
  }
  where.fail("unknown collision geometry type");
}

Visual to_visual(const urdf::Visual& visual, const std::filesystem::path& urdf_folder, const Place& where) {
  where.require(visual.geometry != nullptr, "a <visual> without <geometry>");
  Visual result;
  result.X_LV = to_pose(visual.origin);
  if (visual.material) {
    const urdf::Color& c = visual.material->color;
    result.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
  }
  const urdf::Geometry& geometry = *visual.geometry;
  switch (geometry.type) {
    case urdf::Geometry::SPHERE:
      result.shape = Visual::Shape::kSphere;
      result.size = Vec3(static_cast<const urdf::Sphere&>(geometry).radius, 0, 0);
      where.require(std::isfinite(result.size.x()) && result.size.x() > 0, "visual sphere radius must be > 0");
      break;
    case urdf::Geometry::BOX: {
      const urdf::Vector3& size = static_cast<const urdf::Box&>(geometry).dim;
      result.shape = Visual::Shape::kBox;
      result.size = Vec3(size.x, size.y, size.z);
      where.require(result.size.allFinite() && (result.size.array() > 0).all(), "visual box size must be > 0");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      result.shape = Visual::Shape::kCylinder;
      result.size = Vec3(cylinder.radius, cylinder.length, 0);
      where.require(std::isfinite(cylinder.radius) && cylinder.radius > 0 && std::isfinite(cylinder.length) &&
                        cylinder.length > 0,
                    "visual cylinder radius and length must be > 0");
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      result.shape = Visual::Shape::kMesh;
      result.mesh = resolve_mesh(mesh.filename, urdf_folder, where);
      result.scale = Vec3(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      // Only rendering draws it, late; reading it now finds a file that is not a mesh at load time.
      try {
        load_mesh(result.mesh, result.scale);
      } catch (const InputError& error) {
        where.fail(std::string("visual ") + error.what());
      }
      break;
    }
  }
  return result;
}

Inertial to_inertial(const urdf::Inertial& inertial, const Place& where) {
  where.require(std::isfinite(inertial.mass) && inertial.mass >= 0,
                "<inertial> mass must be finite and >= 0 kg (got " + full_precision(inertial.mass) + ")");
  Mat3 I;
  I << inertial.ixx, inertial.ixy, inertial.ixz, inertial.ixy, inertial.iyy, inertial.iyz, inertial.ixz,
      inertial.iyz, inertial.izz;
  where.require(I.allFinite(), "<inertial> inertia entries must be finite");
  if (inertial.mass > 0) {
    const Vec3 principal = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues();
    std::ostringstream values;
    values.precision(17);
    values << principal.transpose();
    where.require(principal.minCoeff() > 0,
                  "<inertial> inertia must be positive definite for a link with mass (principal moments " +
                      values.str() + " kg·m²)");
  }
  const Pose X_LI = to_pose(inertial.origin);
  Inertial result;
  result.mass = inertial.mass;
  result.p_LCm = X_LI.translation();
  result.I_Cm_L = X_LI.linear() * I * X_LI.linear().transpose();
  return result;
}

}  // namespace

Mat3 rotation_from_rpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

KinematicChain KinematicChain::load_urdf(const std::filesystem::path& urdf_path) {
  const std::string file = urdf_path.string();
  const std::string text = read_input_file(urdf_path, "URDF", kMaxTextInputBytes);
  const XmlModel xml = read_xml_model(text, file);
  const Tree tree = check_tree(xml, file);
  const urdf::ModelInterfaceSharedPtr model = parse_with_urdfdom(text, file);
  const std::filesystem::path folder = std::filesystem::absolute(urdf_path).parent_path();

  KinematicChain chain;
  chain.name_ = model->getName();
  chain.source_ = urdf_path;
  std::map<std::string, const XmlLink*> xml_link_of;
  for (const XmlLink& link : xml.links) xml_link_of[link.name] = &link;

  // Depth-first from the root, children in document order: links and joints come out topologically.
  std::vector<std::pair<const XmlLink*, int>> stack{{tree.root, -1}};
  while (!stack.empty()) {
    const auto [xml_link, parent_joint] = stack.back();
    stack.pop_back();
    const Place where{file, xml_link->line, "link " + in_quotes(xml_link->name)};
    const urdf::LinkConstSharedPtr urdf_link = model->getLink(xml_link->name);
    where.require(urdf_link != nullptr, "not found by the URDF parser");

    Link link;
    link.name = xml_link->name;
    link.parent_joint = parent_joint;
    if (urdf_link->inertial) link.inertial = to_inertial(*urdf_link->inertial, where);
    if (!xml_link->ferry_ellipsoids_L.empty()) {
      link.ellipsoids_L = xml_link->ferry_ellipsoids_L;  // the extension replaces collision geometry
    } else {
      for (const urdf::CollisionSharedPtr& collision : urdf_link->collision_array) {
        add_collision_ellipsoids(*collision, folder, where, link.ellipsoids_L);
      }
    }
    for (const urdf::VisualSharedPtr& visual : urdf_link->visual_array) {
      link.visuals.push_back(to_visual(*visual, folder, where));
    }
    const int link_index = static_cast<int>(chain.links_.size());
    chain.links_.push_back(std::move(link));
    if (parent_joint >= 0) chain.joints_[parent_joint].child_link = link_index;

    const auto children = tree.child_joints_of.find(xml_link->name);
    if (children == tree.child_joints_of.end()) continue;
    // Pushed in reverse so that the first child in the document is visited first.
    for (auto it = children->second.rbegin(); it != children->second.rend(); ++it) {
      const XmlJoint& xml_joint = **it;
      const Place joint_place{file, xml_joint.line, "joint " + in_quotes(xml_joint.name)};
      const urdf::JointConstSharedPtr urdf_joint = model->getJoint(xml_joint.name);
      joint_place.require(urdf_joint != nullptr, "not found by the URDF parser");
      Joint joint;
      joint.name = xml_joint.name;
      joint.parent_link = link_index;
      joint.X_PJ = to_pose(urdf_joint->parent_to_joint_origin_transform);
      if (xml_joint.type == "fixed") {
        joint.type = JointType::kFixed;
      } else {
        joint.type = xml_joint.type == "prismatic" ? JointType::kPrismatic : JointType::kRevolute;
        const Vec3 axis(urdf_joint->axis.x, urdf_joint->axis.y, urdf_joint->axis.z);
        joint_place.require(axis.allFinite() && axis.norm() > 1e-12, "axis must be a non-zero vector");
        joint.axis_J = axis.normalized();
        if (urdf_joint->limits) {
          joint.effort = urdf_joint->limits->effort;
          joint.velocity = urdf_joint->limits->velocity;
          if (xml_joint.type != "continuous") {
            joint.lower = urdf_joint->limits->lower;
            joint.upper = urdf_joint->limits->upper;
            joint_place.require(joint.lower <= joint.upper,
                                "limit lower " + full_precision(joint.lower) + " exceeds upper " +
                                    full_precision(joint.upper));
          }
        }
        if (xml_joint.type == "continuous") {
          joint.lower = -kUnlimited;
          joint.upper = kUnlimited;
        }
      }
      const int joint_index = static_cast<int>(chain.joints_.size());
      chain.joints_.push_back(joint);
      stack.emplace_back(xml_link_of.at(xml_joint.child), joint_index);
    }
  }
  // Generalized coordinates in joint order (topological), so q = [x, y, θ] for the paper's agents.
  for (int j = 0; j < static_cast<int>(chain.joints_.size()); ++j) {
    if (chain.joints_[j].type == JointType::kFixed) continue;
    chain.joints_[j].q_index = chain.num_positions_++;
    chain.joint_of_position_.push_back(j);
  }

  if (!xml.end_effector.empty()) {
    chain.end_effector_link_ = chain.link_index(xml.end_effector);
    chain.end_effector_declared_ = true;
  } else {
    std::vector<bool> has_child(chain.links_.size(), false);
    for (const Joint& joint : chain.joints_) has_child[joint.parent_link] = true;
    for (int i = static_cast<int>(chain.links_.size()) - 1; i >= 0; --i) {
      if (!has_child[i]) {
        chain.end_effector_link_ = i;
        break;
      }
    }
  }
  return chain;
}

int KinematicChain::link_index(const std::string& link_name) const {
  for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
    if (links_[i].name == link_name) return i;
  }
  return -1;
}

const Joint& KinematicChain::joint_of_position(int i) const {
  FERRY_CHECK(i >= 0 && i < num_positions_);
  return joints_[joint_of_position_[i]];
}

int KinematicChain::num_ellipsoids() const {
  int count = 0;
  for (const Link& link : links_) count += static_cast<int>(link.ellipsoids_L.size());
  return count;
}

// Kept out of line: link_poses and jacobian run on hot paths, and the message is built only on failure.
void KinematicChain::throw_position_count_mismatch(Eigen::Index given) const {
  throw InputError(name_ + ": q has " + std::to_string(given) + " entries, the chain has " + std::to_string(num_positions_) +
                   " positions");
}

double KinematicChain::total_mass() const {
  double mass = 0;
  for (const Link& link : links_) mass += link.inertial.mass;
  return mass;
}

std::vector<double> KinematicChain::subtree_masses() const {
  std::vector<double> mass(links_.size());
  for (std::size_t l = 0; l < links_.size(); ++l) mass[l] = links_[l].inertial.mass;
  // Joints are in topological order: in reverse, every child's subtree is complete before its parent's.
  for (auto joint = joints_.rbegin(); joint != joints_.rend(); ++joint) mass[joint->parent_link] += mass[joint->child_link];
  return mass;
}

std::vector<Pose> KinematicChain::link_poses(const Eigen::VectorXd& q, const Pose& X_WR) const {
  std::vector<Pose> X_WL;
  link_poses(q, X_WR, X_WL);
  return X_WL;
}

void KinematicChain::link_poses(const Eigen::VectorXd& q, const Pose& X_WR, std::vector<Pose>& X_WL) const {
  if (q.size() != num_positions_) throw_position_count_mismatch(q.size());
  // Every link but a root is written by its parent joint below, so only the roots are set here (this
  // runs for every moving agent in every step).
  X_WL.resize(links_.size());
  for (std::size_t l = 0; l < links_.size(); ++l) {
    if (links_[l].parent_joint < 0) X_WL[l] = X_WR;
  }
  for (const Joint& joint : joints_) {
    // X_WC = X_WP X_PJ X_JC with X_JC the joint's motion (child frame in the joint frame): a rotation
    // about the axis, a translation along it, or (fixed) the identity, whose product is not formed.
    // A rotation moves no origin: only the rotation part of the product is formed.
    Pose& X_WC = X_WL[joint.child_link];
    X_WC = X_WL[joint.parent_link] * joint.X_PJ;
    if (joint.type == JointType::kRevolute) {
      X_WC.linear() = X_WC.linear() * Eigen::AngleAxisd(q[joint.q_index], joint.axis_J).toRotationMatrix();
    } else if (joint.type == JointType::kPrismatic) {
      X_WC.translation() += X_WC.linear() * (q[joint.q_index] * joint.axis_J);
    }
  }
}

std::vector<Ellipsoid> KinematicChain::posed_ellipsoids(const std::vector<Pose>& X_WL) const {
  FERRY_CHECK(X_WL.size() == links_.size());
  std::vector<Ellipsoid> posed;
  posed.reserve(num_ellipsoids());
  for (std::size_t i = 0; i < links_.size(); ++i) {
    for (const Ellipsoid& e : links_[i].ellipsoids_L) posed.push_back(e.transformed(X_WL[i]));
  }
  return posed;
}

std::vector<EllipsoidId> KinematicChain::ellipsoid_ids() const {
  std::vector<EllipsoidId> ids;
  for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
    for (int k = 0; k < static_cast<int>(links_[i].ellipsoids_L.size()); ++k) ids.push_back({i, k});
  }
  return ids;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> KinematicChain::jacobian(const Eigen::VectorXd& q,
                                                                  const std::vector<Pose>& X_WL, int link,
                                                                  const Vec3& p_W) const {
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  jacobian(q, X_WL, link, p_W, J);
  return J;
}

template <typename Visit>
void KinematicChain::for_each_column(const std::vector<Pose>& X_WL, int link, const Vec3& p_W, Visit visit) const {
  FERRY_CHECK(X_WL.size() == links_.size());
  FERRY_CHECK(link >= 0 && link < static_cast<int>(links_.size()));
  // Walk from the link to the root; each moving joint contributes its column. The child frame of a joint
  // has the joint's origin and axis (URDF: the child link frame is the joint frame after the motion).
  for (int joint_index = links_[link].parent_joint; joint_index >= 0;
       joint_index = links_[joints_[joint_index].parent_link].parent_joint) {
    const Joint& joint = joints_[joint_index];
    if (joint.type == JointType::kFixed) continue;
    const Pose& X_WC = X_WL[joint.child_link];
    const Vec3 axis_W = X_WC.linear() * joint.axis_J;
    if (joint.type == JointType::kPrismatic) {
      visit(joint.q_index, axis_W, Vec3::Zero());
    } else {
      visit(joint.q_index, Vec3(axis_W.cross(p_W - X_WC.translation())), axis_W);
    }
  }
}

void KinematicChain::jacobian(const Eigen::VectorXd& q, const std::vector<Pose>& X_WL, int link, const Vec3& p_W,
                              Eigen::Matrix<double, 6, Eigen::Dynamic>& J) const {
  if (q.size() != num_positions_) throw_position_count_mismatch(q.size());
  J.setZero(6, num_positions_);
  for_each_column(X_WL, link, p_W, [&](int index, const Vec3& linear, const Vec3& angular) {
    J.block<3, 1>(0, index) = linear;
    J.block<3, 1>(3, index) = angular;
  });
}

void KinematicChain::linear_jacobian_transpose_times(const std::vector<Pose>& X_WL, int link, const Vec3& p_W,
                                                     const Vec3& f_W, Eigen::VectorXd& tau) const {
  // Column by column, as Jᵀ f of the formed J would be (a coordinate no joint on the path moves: 0·f).
  tau.resize(num_positions_);
  for (int k = 0; k < num_positions_; ++k) tau[k] = Vec3::Zero().dot(f_W);
  for_each_column(X_WL, link, p_W, [&](int index, const Vec3& linear, const Vec3&) { tau[index] = linear.dot(f_W); });
}

}  // namespace ferry::geometry
