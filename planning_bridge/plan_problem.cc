#include "planning_bridge/plan_problem.h"

#include <algorithm>
#include <memory>

#include "common/count_text.h"
#include "common/errors.h"
#include "common/read_file.h"
#include "ltl/automata/hoa.h"

namespace ferry::planning_bridge {

ltl::PlanningProblem planning_problem_from(const scenario::Scenario& scenario, const PlanCostOptions& costs) {
  ltl::PlanningProblem problem;
  for (const scenario::Region& region : scenario.regions) {
    problem.regions.push_back(region.name);
    problem.region_capacity.push_back(region.capacity);
  }
  const size_t K = scenario.regions.size();
  problem.region_distance.assign(K, std::vector<double>(K, 0.0));
  for (size_t a = 0; a < K; ++a)
    for (size_t b = 0; b < K; ++b)
      problem.region_distance[a][b] = (scenario.regions[a].ball.center - scenario.regions[b].ball.center).norm();
  for (const scenario::Agent& agent : scenario.agents)
    problem.agents.push_back({agent.name, agent.start_region, agent.labels, agent.task});
  for (const scenario::Object& object : scenario.objects)
    problem.objects.push_back({object.name, object.start_region, object.labels, object.task, object.carriers});
  problem.initial_grasp = scenario.initial_grasp;
  problem.cost.motion = costs.motion;
  problem.cost.manipulation = costs.manipulation;
  problem.cost.idle_round = costs.idle_round;
  problem.beta = costs.beta;
  return problem;
}

ltl::Plan plan_for(const ltl::PlanningProblem& problem, const std::filesystem::path& automaton_path,
                   const ltl::PlanningProgressCallback& progress) {
  const std::string source = automaton_path.string();
  ltl::Plan plan = automaton_path.empty()
                       ? ltl::plan(problem, progress)
                       : ltl::plan_with_automaton(problem, ltl::read_hoa(read_input_file(automaton_path, "--automaton", kMaxTextInputBytes), source),
                                                  source, progress);
  // A proposition no label set provides is bad input: exit 2 before any output (the status stays a
  // value in ltl/, whose callers need not be command lines).
  require_input(plan.status != ltl::PlanStatus::kUnknownProposition, plan.message);
  return plan;
}

ltl::PlanningProgressCallback planning_progress(const ltl::PlanningProblem& problem, double interval, const ProgressLine& say) {
  if (!say) return {};
  auto throttle = std::make_shared<CounterThrottle>(interval);
  return [&problem, throttle, say](const ltl::PlanningProgress& p) {
    if (!throttle->due()) return;
    const double elapsed = throttle->elapsed();
    double at_most = std::max(0.0, problem.limits.max_seconds - elapsed);
    std::string line;
    if (p.phase == ltl::PlanningProgress::Phase::kExplore) {
      const std::uint64_t bound = ltl::state_bound(static_cast<int>(problem.regions.size()), static_cast<int>(problem.agents.size()),
                                                   static_cast<int>(problem.objects.size()));
      if (p.done > 0 && bound > p.done)
        at_most = std::min(at_most, elapsed / static_cast<double>(p.done) * static_cast<double>(bound - p.done));
      line = "plan: exploring the transition system, " + grouped(p.known) + (p.known == 1 ? " state" : " states") +
             " discovered (at most " + grouped(bound) + " by Remark 2), " + grouped(p.done) + " expanded";
    } else {
      line = "plan: searching the product, " + grouped(p.done) + " nodes expanded, " + grouped(p.known) + " product states reached";
    }
    say(line + ", " + duration_text(elapsed) + " so far, at most " + duration_text(at_most) + " left");
  };
}

void require_plan_matches(const scenario::Scenario& scenario, const ltl::PlanDocument& plan,
                          const std::string& plan_path) {
  auto check_names = [&](const std::vector<std::string>& in_plan, std::vector<std::string> in_scenario,
                         const char* field) {
    require_input(in_plan == in_scenario, plan_path + ": " + field + " do not match the scenario " +
                                              scenario.source.string() + " (same names, same order)");
  };
  std::vector<std::string> names;
  for (const auto& r : scenario.regions) names.push_back(r.name);
  check_names(plan.regions, names, "regions");
  names.clear();
  for (const auto& a : scenario.agents) names.push_back(a.name);
  check_names(plan.agents, names, "agents");
  names.clear();
  for (const auto& o : scenario.objects) names.push_back(o.name);
  check_names(plan.objects, names, "objects");
  const DiscreteNames rules = scenario.names();
  require_input(plan.region_capacity == rules.region_capacity && plan.object_carriers == rules.object_carriers,
                plan_path + ": the region capacities or object carriers do not match the scenario " + scenario.source.string());
  if (plan.plan.suffix.empty()) return;
  const DiscreteState& first = plan.plan.prefix.empty() ? plan.plan.suffix.front() : plan.plan.prefix.front();
  const scenario::DiscreteState initial = scenario.initial_state();
  require_input(first == initial, plan_path + ": the plan does not start in the scenario's initial state");
}

}  // namespace ferry::planning_bridge
