#pragma once
// The discrete planning problem of Sec. 4.2, free of physics: K regions, N agents and M objects with
// their service labels and LTL tasks, the initial grasps, and the cost model. The app builds it from a
// scenario (planning_bridge/plan_problem.h); tests and benchmarks build it in code.
#include <cstdint>
#include <string>
#include <vector>

namespace ferry::ltl {

/// An agent (Sec. 3): where it starts, which services L_i(π_k) each region offers it, and its task φ_i.
struct AgentSpec {
  std::string name;
  int start_region = 0;
  /// services[k] = L_i(π_k): the atomic propositions that hold while the agent is in region k.
  std::vector<std::vector<std::string>> services;
  /// φ_i in Spot or Spin syntax; "" means no task (true).
  std::string task;
};

/// An object (Sec. 3): start region, services L_Oj(π_k) and task φ_Oj.
struct ObjectSpec {
  std::string name;
  int start_region = 0;
  std::vector<std::vector<std::string>> services;
  std::string task;
};

/// How a motion (goto or transport) between two regions is charged.
enum class MotionCost {
  kUnit,            ///< every motion costs 1
  kRegionDistance,  ///< a motion from π_k to π_k' costs region_distance[k][k'] (m)
};

/// The cost of one TS transition (one synchronized round) is the sum over agents of their action
/// costs: motions as `motion`, grasp and release `manipulation` each, idle 0. The round in which
/// every agent idles (the self-loop) costs `idle_round`, so that no cycle is free and no plan can
/// stall at zero cost.
struct CostModel {
  MotionCost motion = MotionCost::kUnit;
  double manipulation = 1.0;  ///< cost of one grasp or one release (same unit as motions)
  double idle_round = 1.0;    ///< cost of a round in which nobody acts (> 0)
};

/// What one planning run may spend (docs/robustness.md, "Limits"). The TS, the product search and
/// the lap relations grow with the problem (K^{N+M} states, Remark 2) and the automaton (|Q|² per
/// relation); past either limit, plan() stops with status budget_exceeded instead of exhausting the
/// machine. The defaults leave a 2-core 8 GiB machine usable and are ~4x what the benchmark's
/// largest case (K8N4M2: 270 MiB, 10 s) needs.
struct PlanningLimits {
  std::uint64_t max_memory_bytes = std::uint64_t{1024} << 20;  ///< estimated bytes of planning data
  double max_seconds = 300;                                    ///< wall clock from the start of plan()
};

/// Largest beta, manipulation cost and idle-round cost. A plan's cost sums at most a few million
/// rounds of costs this large times beta, ~1e18, far from overflow; with beta = 1e308 the cost of
/// every lasso was infinite and a satisfiable problem came out "unsatisfiable".
inline constexpr double kMaxCostWeight = 1e6;

struct PlanningProblem {
  std::vector<std::string> regions;  ///< π_1 … π_K, names unique
  /// K×K distances between region centres (m): symmetric, zero diagonal, positive elsewhere.
  /// Required for MotionCost::kRegionDistance, may be empty for kUnit.
  std::vector<std::vector<double>> region_distance;
  std::vector<AgentSpec> agents;
  std::vector<ObjectSpec> objects;
  /// Per agent: the index of the object it holds at t = 0, or -1. Empty means nobody holds anything.
  std::vector<int> initial_grasp;
  CostModel cost;
  /// Weight of one period of the cycle in the plan cost: prefix + beta · suffix (P_MAS_TG's β).
  double beta = 10.0;
  PlanningLimits limits;
};

/// Checks the problem: names unique and non-empty, label tables K long, start regions valid and
/// distinct for agents and for objects (Def. 7 (i)), grasps co-located and exclusive, costs positive,
/// distances symmetric. Throws ferry::InputError naming the field and value, e.g.
/// "planning problem: agents[1].start_region 3 is out of range (K = 2)".
void validate(const PlanningProblem& problem);

}  // namespace ferry::ltl

namespace ferry::ltl {

/// The scaling family of the planning benchmark: K regions r1 … rK, N agents, M objects; agent i
/// (1-based) must alternate forever between regions ((i−1) mod K)+1 and (i mod K)+1,
/// G F (ai_at_rx & F ai_at_ry), object j between ((N+j−1) mod K)+1 and ((N+j) mod K)+1; agent i
/// starts in region i, object j in region j, nothing grasped; unit costs and β = 10. Services:
/// agent i has "ai_at_rk" in region k, object j "oj_at_rk".
PlanningProblem scaling_family_problem(int K, int N, int M);

}  // namespace ferry::ltl
