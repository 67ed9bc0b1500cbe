#pragma once
// Turns a scenario and one trajectory sample into things to draw: the workspace floor and boundary,
// the regions of interest with their names and services, the agents (their URDF visuals or their
// ellipsoid unions) and the objects, in a fixed colour per agent, object and region.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "scenario/trajectory.h"
#include "viz/draw_scene.h"

namespace ferry::viz {

/// The colour of agent i, object j and region k in every figure.
Color agent_color(int agent);
Color object_color(int object);
/// Region colours are opaque; the scene draws them translucent.
Color region_color(int region);

struct SceneOptions {
  bool ellipsoids = false;     ///< bodies as their ellipsoid unions (the paper's collision volumes)
  bool region_labels = true;   ///< region names (and services) next to each region
  bool region_services = true; ///< the services under each region's name (region_label_lines)
  double label_height_px = 15;
  double region_opacity = 0.30;
  double body_opacity = 1.0;   ///< < 1 draws the bodies translucent ("ghosts")
};

/// The scenario's start as a trajectory sample: q_i(0), x_Oj(0) and the initial grasps.
scenario::TrajectorySample initial_sample(const scenario::Scenario& scenario);

class ScenarioScene {
 public:
  /// Loads every visual mesh of the scenario's agents and objects. Throws ferry::InputError naming
  /// the mesh file when one cannot be read. Keeps a reference to `scenario`.
  explicit ScenarioScene(const scenario::Scenario& scenario);

  const scenario::Scenario& scenario() const { return scenario_; }

  /// Floor disc, boundary circle, regions and (when options.region_labels) their labels.
  void add_environment(DrawScene& scene, const SceneOptions& options) const;
  /// Every agent and object posed as in `sample`, and its cooperative groups (add_groups).
  void add_bodies(DrawScene& scene, const scenario::TrajectorySample& sample, const SceneOptions& options) const;
  /// The cooperative groups of `sample` (an object its grasp column gives to several holders,
  /// docs/formats.md): per group a ring on the floor in the object's colour around the holders and
  /// the object (every ellipsoid of theirs inside it), labelled "a1+a2 carry bar" when the bodies are
  /// opaque (not for the faint start poses of Fig. 2).
  void add_groups(DrawScene& scene, const scenario::TrajectorySample& sample, const SceneOptions& options) const;

  /// Position of agent i's end-effector link origin (m).
  geometry::Vec3 end_effector_position(int agent, const Eigen::VectorXd& q) const;
  /// Position of agent i's base (the link moved by its planar base joints) (m).
  geometry::Vec3 base_position(int agent, const Eigen::VectorXd& q) const;
  /// The text next to region k: its name and, on the next lines (wrapped after about 24
  /// characters), the services any agent or object has there (Sec. 3's labelling functions L_i,
  /// L_Oj) in braces: "{a1_home, charging," / "a2_home}". Only the name when there are none.
  std::vector<std::string> region_label_lines(int region) const;

 private:
  struct PartMesh {
    int link = -1;
    MeshPtr mesh;
    Eigen::Affine3d X_LM;  ///< mesh frame in the link frame, including the visual's scale or size
    bool primary = false;  ///< the body's first visual (shown in the full body colour)
  };
  void add_parts(DrawScene& scene, const std::vector<PartMesh>& parts, const std::vector<geometry::Pose>& X_WL,
                 const Color& color, double opacity) const;
  void add_ellipsoids(DrawScene& scene, const geometry::KinematicChain& chain,
                      const std::vector<geometry::Pose>& X_WL, const Color& color, double opacity) const;

  const scenario::Scenario& scenario_;
  std::vector<std::vector<PartMesh>> agent_parts_, object_parts_;
  std::vector<int> base_link_;  ///< per agent: the link moved by its base joints
};

}  // namespace ferry::viz
