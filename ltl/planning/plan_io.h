#pragma once
// plan.json (written by `ferry plan`, read by the simulator, the verifier and the renderer) and the
// DOT picture of the transition system. The JSON layout is documented in docs/planning.md.
#include <filesystem>
#include <string>
#include <vector>

#include "ltl/planning/planner.h"
#include "ltl/planning/planning_problem.h"
#include "ltl/planning/transition_system.h"

namespace ferry::ltl {

/// The content of a plan.json. States and actions index into `regions`, `agents`, `objects`.
struct PlanDocument {
  std::vector<std::string> regions, agents, objects;
  /// The capacity rule the plan obeys, per region and per object (all 1 in a ferry-plan-1 file,
  /// which predates cooperative objects).
  std::vector<int> region_capacity, object_carriers;
  Plan plan;
  /// Rounds of the prefix: prefix[i] → prefix[i+1], the last one into suffix[0].
  std::vector<Round> prefix_rounds;
  /// Rounds of one period of the suffix: suffix[i] → suffix[i+1], the last one back to suffix[0].
  std::vector<Round> suffix_rounds;
  bool has_timing = false;
};

/// The rounds of a plan (see PlanDocument), derived from its states.
void plan_rounds(const Plan& plan, std::vector<Round>& prefix_rounds, std::vector<Round>& suffix_rounds);

/// plan.json text. Without `include_timing` the file is a function of the problem only (byte-identical
/// run to run); with it, a top-level "timing" object holds the measured seconds. A problem with a
/// region capacity or an object's carriers above 1 is written as ferry-plan-2 (with
/// "region_capacity" and "carriers"), any other as ferry-plan-1, the format before cooperative
/// objects (docs/planning.md), so that a reader that knows only the latter refuses joint rounds.
std::string plan_to_json(const PlanningProblem& problem, const Plan& plan, bool include_timing);
/// Writes plan_to_json atomically.
void write_plan_json(const std::filesystem::path& path, const PlanningProblem& problem, const Plan& plan,
                     bool include_timing);

/// Parses plan.json text (ferry-plan-1 or ferry-plan-2); throws ferry::InputError "source_name: field:
/// problem" on malformed content, unknown names, states outside the capacity rule (check_state), or
/// rounds that do not match the states.
PlanDocument parse_plan_json(const std::string& text, const std::string& source_name);
PlanDocument read_plan_json(const std::filesystem::path& path);

inline constexpr int kMaxDotStates = 10000;
inline constexpr std::uint64_t kMaxDotTransitions = 200000;

/// The reachable TS in Graphviz DOT: nodes "s<id>" in breadth-first order from the initial state
/// (stable run to run), labelled "(pi1, pi2, pi1, AG1,0, AG2,0)" as in Fig. 3 (agent regions, object
/// regions, grasp AG_{i,j} with j the 1-based object index, 0 = free). The initial state is filled
/// green, the plan's states and rounds are drawn thick blue with their round numbers; the all-idle
/// self-loops are left out (as in Fig. 3). `plan` may be null (TS only) or unsatisfied.
/// A TS beyond kMaxDotStates states or kMaxDotTransitions transitions (a graph nobody can read, of
/// megabytes) throws ferry::InputError naming its size; exploring it is bounded by problem.limits.
std::string transition_system_dot(const PlanningProblem& problem, const Plan* plan);

}  // namespace ferry::ltl
