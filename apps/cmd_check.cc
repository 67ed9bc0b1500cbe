// `ferry check SCENARIO...`: load and validate scenarios, print what they contain.
#include <CLI/CLI.hpp>

#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "apps/command_registry.h"
#include "pipeline/plan_problem.h"
#include "common/echoed.h"
#include "common/errors.h"
#include "ltl/formula.h"
#include "ltl/planner.h"
#include "scenario/scenario.h"

namespace ferry::app {
namespace {

std::string point(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return out.str();
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// A task must parse and may name only the owner's own services (Sec. 3: phi_i is over Psi_i).
// Returns the problem, "" if none; syntax errors are bad input and throw.
std::string check_task(const std::string& file, const std::string& field, const std::string& task,
                       const std::vector<std::vector<std::string>>& labels) {
  if (task.empty()) return "";
  const ltl::ParseResult parsed = ltl::parse_formula(task);
  if (!parsed.formula) throw InputError(file + ": " + field + ": \"" + echoed(task) + "\" : " + parsed.diagnostics.front().to_string());
  std::set<std::string> services;
  for (const auto& region_services : labels) services.insert(region_services.begin(), region_services.end());
  for (const std::string& proposition : ltl::atomic_propositions(*parsed.formula)) {
    if (!services.count(proposition))
      return field + ": proposition '" + proposition + "' is not among the services of its labels (" +
             joined({services.begin(), services.end()}) + ")";
  }
  return "";
}

void print_summary(const scenario::Scenario& s) {
  std::cout << s.name << "  (" << s.source.string() << ")\n";
  std::cout << "  workspace  centre " << point(s.workspace.center) << " m, radius " << s.workspace.radius << " m\n";
  std::cout << "  regions    " << s.regions.size() << ":";
  for (const scenario::Region& r : s.regions) std::cout << "  " << r.name << " " << point(r.ball.center) << " r " << r.ball.radius;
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
      command.add_option("SCENARIO", *files, "Scenario YAML files (docs/scenario.md)")->required();
      command.footer("Exit code 0 when every scenario is valid, 1 when a task cannot be planned as written\n"
                     "(a proposition its labels do not provide), 2 on a file that is not a valid scenario.");
      return [files]() {
        int exit_code = kSuccess;
        for (const std::string& file : *files) {
          const scenario::Scenario s = scenario::load_scenario(file);
          print_summary(s);
          std::vector<std::string> problems;
          for (std::size_t i = 0; i < s.agents.size(); ++i) {
            const std::string p = check_task(file, "agents[" + std::to_string(i) + "].task", s.agents[i].task, s.agents[i].labels);
            if (!p.empty()) problems.push_back(p);
          }
          for (std::size_t j = 0; j < s.objects.size(); ++j) {
            const std::string p = check_task(file, "objects[" + std::to_string(j) + "].task", s.objects[j].task, s.objects[j].labels);
            if (!p.empty()) problems.push_back(p);
          }
          // What `plan` and `run` refuse before they plan (the planning problem's rules, the transition
          // system's size limits) is refused here too. A scenario with explicit rounds is not planned.
          if (s.rounds.empty()) {
            try {
              ltl::transition_system_for(pipeline::planning_problem_from(s));
            } catch (const InputError& error) {
              throw InputError(file + ": " + error.what());
            }
          }
          for (const std::string& p : problems) std::cout << "  problem    " << p << "\n";
          std::cout << (problems.empty() ? "  OK\n" : "  FAILED\n");
          if (!problems.empty()) exit_code = kCheckFailed;
        }
        return exit_code;
      };
    }};

}  // namespace
}  // namespace ferry::app
