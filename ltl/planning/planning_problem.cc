#include "ltl/planning/planning_problem.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "common/errors.h"

namespace ferry::ltl {
namespace {

const std::string kWhere = "planning problem: ";

template <class Spec>
void validate_entities(const std::vector<Spec>& entities, const char* field, int num_regions) {
  std::set<std::string> names;
  for (size_t e = 0; e < entities.size(); ++e) {
    const Spec& entity = entities[e];
    const std::string where = kWhere + field + "[" + std::to_string(e) + "]";
    require_input(!entity.name.empty(), where + ".name is empty");
    require_input(names.insert(entity.name).second, where + ".name '" + entity.name + "' is used twice");
    require_input(entity.start_region >= 0 && entity.start_region < num_regions,
                  where + ".start_region " + std::to_string(entity.start_region) +
                      " is out of range (K = " + std::to_string(num_regions) + ")");
    require_input(static_cast<int>(entity.services.size()) == num_regions,
                  where + ".services has " + std::to_string(entity.services.size()) +
                      " entries, expected one per region (" + std::to_string(num_regions) + ")");
  }
}

// Def. 7 (i) at the start, with the capacity rule: at most capacity(k) agents and one object in π_k.
template <class Spec>
void validate_start_occupancy(const std::vector<Spec>& entities, const char* field, const std::vector<int>& capacity) {
  std::vector<int> count(capacity.size(), 0);
  for (size_t e = 0; e < entities.size(); ++e) {
    const int k = entities[e].start_region;
    require_input(++count[k] <= capacity[k], kWhere + field + "[" + std::to_string(e) + "].start_region " + std::to_string(k) +
                                                 " is already taken by " +
                                                 (capacity[k] == 1 ? std::string("another entry") : std::to_string(capacity[k]) + " other entries") +
                                                 " of " + field);
  }
}

}  // namespace

void validate(const PlanningProblem& problem) {
  const int K = static_cast<int>(problem.regions.size());
  require_input(K > 0, kWhere + "regions is empty");
  std::set<std::string> region_names;
  for (int k = 0; k < K; ++k) {
    require_input(!problem.regions[k].empty(), kWhere + "regions[" + std::to_string(k) + "] is empty");
    require_input(region_names.insert(problem.regions[k]).second,
                  kWhere + "region name '" + problem.regions[k] + "' is used twice");
  }
  validate_entities(problem.agents, "agents", K);
  validate_entities(problem.objects, "objects", K);
  const int N = static_cast<int>(problem.agents.size());
  const int M = static_cast<int>(problem.objects.size());
  require_input(problem.region_capacity.empty() || static_cast<int>(problem.region_capacity.size()) == K,
                kWhere + "region_capacity has " + std::to_string(problem.region_capacity.size()) +
                    " entries, expected one per region (" + std::to_string(K) + ") or none");
  std::vector<int> capacity = problem.region_capacity;
  capacity.resize(K, 1);
  int total_capacity = 0, largest_capacity = 0;
  for (int k = 0; k < K; ++k) {
    require_input(capacity[k] >= 1 && capacity[k] <= kMaxRegionCapacity,
                  kWhere + "region_capacity[" + std::to_string(k) + "] must be from 1 to " + std::to_string(kMaxRegionCapacity) +
                      " (got " + std::to_string(capacity[k]) + ")");
    total_capacity += capacity[k];
    largest_capacity = std::max(largest_capacity, capacity[k]);
  }
  require_input(N <= total_capacity, kWhere + "more agents (" + std::to_string(N) + ") than the regions' capacities add up to (" +
                                         std::to_string(total_capacity) + ", Def. 7 (i) with the capacity rule)");
  for (int j = 0; j < M; ++j) {
    const int n = problem.objects[j].carriers;
    const std::string where = kWhere + "objects[" + std::to_string(j) + "].carriers";
    require_input(n >= 1 && n <= std::max(N, 1), where + " must be from 1 to the number of agents (" + std::to_string(N) +
                                                     "), got " + std::to_string(n));
    require_input(n <= largest_capacity, where + " " + std::to_string(n) + " exceeds every region's capacity (largest " +
                                             std::to_string(largest_capacity) + "): its carriers could never stand with it");
  }
  validate_start_occupancy(problem.agents, "agents", capacity);
  validate_start_occupancy(problem.objects, "objects", std::vector<int>(K, 1));

  if (!problem.initial_grasp.empty()) {
    require_input(static_cast<int>(problem.initial_grasp.size()) == N,
                  kWhere + "initial_grasp has " + std::to_string(problem.initial_grasp.size()) +
                      " entries, expected one per agent (" + std::to_string(N) + ")");
    std::vector<int> holders(M, 0);
    for (int i = 0; i < N; ++i) {
      const int j = problem.initial_grasp[i];
      if (j < 0) continue;
      const std::string where = kWhere + "initial_grasp[" + std::to_string(i) + "]";
      require_input(j < M, where + " = " + std::to_string(j) + " is not an object index (M = " +
                               std::to_string(M) + ")");
      require_input(++holders[j] <= problem.objects[j].carriers,
                    where + ": object '" + problem.objects[j].name + "' is held by more than its " +
                        std::to_string(problem.objects[j].carriers) + " carrier" + (problem.objects[j].carriers == 1 ? "" : "s"));
      require_input(problem.agents[i].start_region == problem.objects[j].start_region,
                    where + ": agent '" + problem.agents[i].name + "' and object '" +
                        problem.objects[j].name + "' do not start in the same region");
    }
    for (int j = 0; j < M; ++j)
      require_input(holders[j] == 0 || holders[j] == problem.objects[j].carriers,
                    kWhere + "initial_grasp: object '" + problem.objects[j].name + "' is held by " + std::to_string(holders[j]) +
                        " agents, it takes " + std::to_string(problem.objects[j].carriers) + " carriers (all of them or none)");
  }

  require_input(problem.beta >= 0 && problem.beta <= kMaxCostWeight,
                kWhere + "beta must be from 0 to 1e6 (got " + full_precision(problem.beta) + ")");
  require_input(problem.cost.manipulation > 0 && problem.cost.manipulation <= kMaxCostWeight,
                kWhere + "cost.manipulation must be > 0 and <= 1e6 (got " + full_precision(problem.cost.manipulation) + ")");
  require_input(problem.cost.idle_round > 0 && problem.cost.idle_round <= kMaxCostWeight,
                kWhere + "cost.idle_round must be > 0 and <= 1e6 (got " + full_precision(problem.cost.idle_round) + ")");
  if (problem.cost.motion == MotionCost::kRegionDistance || !problem.region_distance.empty()) {
    const auto& D = problem.region_distance;
    require_input(static_cast<int>(D.size()) == K, kWhere + "region_distance must be " + std::to_string(K) +
                                                       "x" + std::to_string(K) + " (got " +
                                                       std::to_string(D.size()) + " rows)");
    for (int a = 0; a < K; ++a) {
      require_input(static_cast<int>(D[a].size()) == K,
                    kWhere + "region_distance[" + std::to_string(a) + "] must have " + std::to_string(K) +
                        " entries (got " + std::to_string(D[a].size()) + ")");
    }
    for (int a = 0; a < K; ++a) {
      for (int b = 0; b < K; ++b) {
        const std::string where = kWhere + "region_distance[" + std::to_string(a) + "][" + std::to_string(b) + "]";
        require_input(std::isfinite(D[a][b]), where + " is not finite");
        if (a == b) {
          require_input(D[a][b] == 0, where + " must be 0 (got " + full_precision(D[a][b]) + ")");
        } else {
          require_input(D[a][b] > 0, where + " must be > 0 (got " + full_precision(D[a][b]) + ")");
          // The search's lower bounds run on reversed rounds, which cost the same only if D is symmetric.
          require_input(D[a][b] == D[b][a], where + " = " + full_precision(D[a][b]) + " differs from [" +
                                                std::to_string(b) + "][" + std::to_string(a) + "] = " +
                                                full_precision(D[b][a]) + " (must be symmetric)");
        }
      }
    }
  }
}

}  // namespace ferry::ltl

namespace ferry::ltl {

PlanningProblem scaling_family_problem(int K, int N, int M) {
  require_input(K >= 1 && N >= 0 && M >= 0 && N <= K && M <= K,
                "scaling family: need 0 <= N, M <= K (got K = " + std::to_string(K) + ", N = " +
                    std::to_string(N) + ", M = " + std::to_string(M) + ")");
  PlanningProblem problem;
  for (int k = 1; k <= K; ++k) problem.regions.push_back("r" + std::to_string(k));
  auto services = [&](const std::string& name) {
    std::vector<std::vector<std::string>> table(K);
    for (int k = 1; k <= K; ++k) table[k - 1] = {name + "_at_r" + std::to_string(k)};
    return table;
  };
  auto alternation = [&](const std::string& name, int first, int second) {
    return "G F (" + name + "_at_r" + std::to_string(first) + " & F " + name + "_at_r" + std::to_string(second) + ")";
  };
  for (int i = 1; i <= N; ++i) {
    const std::string name = "a" + std::to_string(i);
    problem.agents.push_back({name, i - 1, services(name), alternation(name, (i - 1) % K + 1, i % K + 1)});
  }
  for (int j = 1; j <= M; ++j) {
    const std::string name = "o" + std::to_string(j);
    problem.objects.push_back({name, j - 1, services(name), alternation(name, (N + j - 1) % K + 1, (N + j) % K + 1)});
  }
  return problem;
}

}  // namespace ferry::ltl
