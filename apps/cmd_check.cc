// `ferry check SCENARIO...`: load and validate scenarios, print what they contain.
#include <CLI/CLI.hpp>

#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "apps/command_registry.h"
#include "planning_bridge/plan_problem.h"
#include "common/echoed.h"
#include "common/errors.h"
#include "dynamics/rigid_body_terms.h"
#include "ltl/automata/formula.h"
#include "ltl/planning/planner.h"
#include "scenario/derived_configurations.h"
#include "scenario/scenario.h"

namespace ferry::app {
namespace {

std::string point(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return out.str();
}

std::string number(double value) {
  std::ostringstream out;
  out << std::setprecision(4) << value;
  return out.str();
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// A task must parse and may name only the owner's own services (Sec. 3: phi_i is over Psi_i). Both
// are bad input, as in `plan` and `run` (exit 2).
void check_task(const std::string& file, const std::string& field, const std::string& task,
                const std::vector<std::vector<std::string>>& labels) {
  if (task.empty()) return;
  const ltl::ParseResult parsed = ltl::parse_formula(task);
  if (!parsed.formula) throw InputError(file + ": " + field + ": \"" + echoed(task) + "\" : " + parsed.diagnostics.front().to_string());
  std::set<std::string> services;
  for (const auto& region_services : labels) services.insert(region_services.begin(), region_services.end());
  for (const std::string& proposition : ltl::atomic_propositions(*parsed.formula)) {
    if (!services.count(proposition))
      throw InputError(file + ": " + field + ": proposition '" + echoed(proposition) + "' is not among the services of its labels (" +
                       (services.empty() ? std::string("none") : joined({services.begin(), services.end()})) + ")");
  }
}

// The actuators must at least hold every agent still against gravity in its parking configuration,
// and holding each object in its carrying configuration: the plant clamps each torque to the URDF
// effort limit (docs/dynamics.md), so a load beyond it could never settle and its round would end in a
// timeout. Gravity alone is a necessary condition (the control law (6) adds -k grad(phi) - d qdot on
// top of it).
void check_effort_limits(const std::string& file, const scenario::Scenario& s) {
  const scenario::Region& region = s.regions.front();  // gravity torques translate with the region centre
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const scenario::Agent& agent = s.agents[i];
    auto require_within = [&](const Eigen::VectorXd& torque, const std::string& field, const std::string& what) {
      for (int k = 0; k < torque.size(); ++k) {
        const geometry::Joint& joint = agent.chain->joint_of_position(k);
        const char* unit = joint.type == geometry::JointType::kPrismatic ? " N" : " N m";
        if (joint.effort > 0 && std::abs(torque[k]) > joint.effort)
          throw InputError(file + ": " + field + ": " + what + " joint '" + joint.name + "' of agent " + agent.name + " needs " +
                           number(std::abs(torque[k])) + unit + " against gravity alone, beyond its URDF effort limit of " +
                           number(joint.effort) + unit +
                           " (the actuators saturate there: the agent could not hold still)");
      }
    };
    require_within(dynamics::gravity_vector(*agent.chain, agent.parking_configuration(region)),
                   "agents[" + std::to_string(i) + "].model", "in the parking configuration");
    for (std::size_t j = 0; j < s.objects.size(); ++j) {
      // A cooperative object is held at its grasp points by its group, not by one carry: its
      // load share comes with the cooperative execution (docs/scenario.md, "Cooperative objects").
      if (s.objects[j].carriers > 1) continue;
      const dynamics::HeldLoad load{s.objects[j].chain->links().front().inertial, s.grasp_transform[i][j]};
      require_within(dynamics::gravity_vector(*agent.chain, agent.carrying_configuration(region), dynamics::standard_gravity(), load),
                     "objects[" + std::to_string(j) + "].model",
                     "object " + s.objects[j].name + " (" + number(load.inertial.mass) + " kg) is too heavy: holding it in the carrying configuration,");
    }
  }
}

std::string configuration(const Eigen::VectorXd& q, bool derived) {
  std::ostringstream out;
  out << "[";
  for (Eigen::Index k = 0; k < q.size(); ++k) out << (k ? ", " : "") << std::setprecision(6) << q[k];
  out << "]" << (derived ? " (derived)" : " (given)");
  return out.str();
}

// `check --explain`: the configurations used, given or derived, and how each agent's end-effector
// meets each object in the carrying configuration (docs/scenario.md, "Derived configurations").
void print_explanation(const scenario::Scenario& s) {
  const scenario::Region& region = s.regions.front();
  std::cout << "  configurations (relative to a region centre; reach shown in region " << region.name << ")\n";
  for (const scenario::Agent& a : s.agents) {
    std::cout << "    " << a.name << "  park " << configuration(a.park_offset, a.park_derived) << ", carry "
              << configuration(a.carry_offset, a.carry_derived) << "\n      " << scenario::end_effector_phrase(*a.chain) << "\n";
    for (const scenario::Object& o : s.objects) {
      const scenario::GraspReach reach = scenario::grasp_reach(a, a.carry_offset, o, region);
      std::cout << "      carrying " << o.name << ": end-effector origin at " << point(reach.p_WE) << ", " << number(reach.to_origin)
                << " m from the object's frame origin (grasp point) " << point(reach.p_WO) << ", " << number(reach.to_volume)
                << " m from its collision volume (at most " << scenario::kGraspReach << " m)\n";
    }
  }
  for (const scenario::Object& o : s.objects)
    std::cout << "    " << o.name << "  spot " << configuration(o.spot, o.spot_derived) << "\n";
}

void print_summary(const scenario::Scenario& s) {
  std::cout << s.name << "  (" << s.source.string() << ")\n";
  std::cout << "  workspace  centre " << point(s.workspace.center) << " m, radius " << s.workspace.radius << " m\n";
  std::cout << "  regions    " << s.regions.size() << ":";
  for (const scenario::Region& r : s.regions)
    std::cout << "  " << r.name << " " << point(r.ball.center) << " r " << r.ball.radius << (r.capacity > 1 ? " capacity " + std::to_string(r.capacity) : "");
  std::cout << "\n  agents     " << s.agents.size() << "\n";
  for (const scenario::Agent& a : s.agents) {
    std::vector<std::string> joints;
    for (int j = 0; j < a.chain->num_positions(); ++j) joints.push_back(a.chain->joint_of_position(j).name);
    std::cout << "    " << a.name << "  " << a.model.filename().string() << "  " << a.chain->num_positions() << " joints ("
              << joined(joints) << "), " << a.chain->links().size() << " links, " << a.chain->num_ellipsoids()
              << (a.chain->num_ellipsoids() == 1 ? " ellipsoid, " : " ellipsoids, ") << a.chain->total_mass() << " kg, start " << s.regions[a.start_region].name
              << ", task " << (a.task.empty() ? "(none)" : a.task) << "\n";
  }
  std::cout << "  objects    " << s.objects.size() << "\n";
  for (const scenario::Object& o : s.objects) {
    std::cout << "    " << o.name << "  " << o.model.filename().string() << "  " << o.chain->num_ellipsoids()
              << (o.chain->num_ellipsoids() == 1 ? " ellipsoid, " : " ellipsoids, ")
              << o.chain->total_mass() << " kg, start " << s.regions[o.start_region].name << ", task "
              << (o.task.empty() ? "(none)" : o.task) << "\n";
    if (o.carriers > 1) {
      std::cout << "      " << o.carriers << " carriers, grasp points " << (o.grasps_derived ? "(derived)" : "(given)");
      for (const geometry::Pose& X_OG : o.grasps) std::cout << " " << point(X_OG.translation());
      std::cout << "\n";
    }
  }
  std::vector<std::string> grasps;
  for (std::size_t i = 0; i < s.agents.size(); ++i)
    if (s.initial_grasp[i] >= 0) grasps.push_back(s.agents[i].name + " holds " + s.objects[s.initial_grasp[i]].name);
  std::cout << "  grasped    " << (grasps.empty() ? "nothing" : joined(grasps)) << "\n";
  std::cout << "  rounds     "
            << (s.rounds.empty() ? std::string("none given: the LTL tasks drive the run")
                                 : std::to_string(s.rounds.size()) + " explicit")
            << "\n";
  std::cout << "  control    kappa " << s.control.kappa << ", k " << s.control.k << ", d " << s.control.d << "\n";
  std::cout << "  simulation dt " << s.simulation.dt << " s, max round " << s.simulation.max_round_time << " s, sample "
            << s.simulation.sample_period << " s, epsilon " << s.simulation.epsilon << " m, seed " << s.simulation.seed << "\n";
}

const CommandRegistration registration{
    "check", "Load and validate scenarios; print their bodies, regions and formulas", 10,
    [](CLI::App& command) -> std::function<int()> {
      auto files = std::make_shared<std::vector<std::string>>();
      auto explain = std::make_shared<bool>(false);
      command.add_option("SCENARIO", *files, "Scenario YAML files (docs/scenario.md)")->required();
      command.add_flag("--explain", *explain,
                       "Also print the configurations used (given or derived), each agent's end-effector link and its "
                       "distance to each object's grasp point");
      command.footer("Exit code 0 when every scenario is valid, 2 on the first that is not (the same rules as plan,\n"
                     "simulate and run, which would refuse it as bad input; docs/scenario.md lists every rule).");
      return [files, explain]() {
        for (const std::string& file : *files) {
          const scenario::Scenario s = scenario::load_scenario(file);
          print_summary(s);
          if (*explain) print_explanation(s);
          for (std::size_t i = 0; i < s.agents.size(); ++i)
            check_task(file, "agents[" + std::to_string(i) + "].task", s.agents[i].task, s.agents[i].labels);
          for (std::size_t j = 0; j < s.objects.size(); ++j)
            check_task(file, "objects[" + std::to_string(j) + "].task", s.objects[j].task, s.objects[j].labels);
          check_effort_limits(file, s);
          // What `plan` and `run` refuse before they plan (the planning problem's rules, the transition
          // system's size limits) is refused here too. A scenario with explicit rounds is not planned.
          if (s.rounds.empty()) {
            try {
              ltl::transition_system_for(planning_bridge::planning_problem_from(s));
            } catch (const InputError& error) {
              throw InputError(file + ": " + error.what());
            }
          }
          const std::string cooperative = scenario::cooperative_feature(s);
          std::cout << (cooperative.empty() ? "  OK\n" : "  OK (cooperative: " + cooperative + ")\n");
        }
        return static_cast<int>(kSuccess);
      };
    }};

}  // namespace
}  // namespace ferry::app
