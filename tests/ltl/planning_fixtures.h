#pragma once
// Planning problems shared by the ltl planning tests.
#include "ltl/planning/planning_problem.h"

namespace ferry::ltl::testing {

/// The Sec. 5 / Fig. 3 example: K = 2 regions, agents a1 in π1 (red/blue) and a2 in π2
/// (green/yellow), object o1 in π1 (goal1/goal2), nothing grasped, the paper's three tasks.
inline PlanningProblem fig3_problem() {
  PlanningProblem problem;
  problem.regions = {"pi1", "pi2"};
  problem.agents = {{"a1", 0, {{"red"}, {"blue"}}, "G F (red & F blue)"},
                    {"a2", 1, {{"green"}, {"yellow"}}, "G F (green & F yellow)"}};
  problem.objects = {{"o1", 0, {{"goal1"}, {"goal2"}}, "G F (goal1 & F goal2)"}};
  return problem;
}

/// K regions, N agents in regions 0 … N−1, M objects in regions 0 … M−1, no services, no tasks.
inline PlanningProblem bare_problem(int K, int N, int M) {
  PlanningProblem problem;
  for (int k = 0; k < K; ++k) problem.regions.push_back("r" + std::to_string(k));
  for (int i = 0; i < N; ++i)
    problem.agents.push_back({"a" + std::to_string(i), i, std::vector<std::vector<std::string>>(K), ""});
  for (int j = 0; j < M; ++j)
    problem.objects.push_back({"o" + std::to_string(j), j, std::vector<std::vector<std::string>>(K), ""});
  return problem;
}

}  // namespace ferry::ltl::testing
