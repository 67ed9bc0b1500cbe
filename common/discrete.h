#pragma once
// The discrete layer of Def. 7, one vocabulary for the planner (ltl/), the scenario's explicit rounds
// (scenario/) and everything that executes, records or judges rounds: the state (i), the per-agent
// actions (iii) cases (1)–(4) plus idling, the synchronized round, the rules a round must follow from
// a state and the state it leads to, and the words rounds are written in. Adding an action type
// starts here (docs/architecture.md, "Adding an action type").
//
// Beyond the paper (cooperative transportation, docs/planning.md "Cooperative objects"): an object
// may need several carriers, who grasp, transport and release it together, and a region may hold
// several agents (its capacity). With every capacity and every carrier count 1 the rules are exactly
// Def. 7's.
#include <optional>
#include <string>
#include <vector>

namespace ferry {

/// Largest region capacity (agents per region) anywhere in Ferry.
inline constexpr int kMaxRegionCapacity = 64;

enum class ActionType { kGoto, kTransport, kGrasp, kRelease, kIdle };

/// "goto", "transport", "grasp", "release", "idle": the names used in scenario files and plan.json.
const char* action_name(ActionType type);
/// The action type named `name` (one of the words above), or none.
std::optional<ActionType> action_type_from_name(const std::string& name);
/// goto and transport take the agent to another region; grasp, release and idle keep it in place.
bool changes_region(ActionType type);

/// A state of Def. 7 (i): region index of every agent and object, and per agent the index of the
/// object it holds (-1 = AG_{i,0}, free).
struct DiscreteState {
  std::vector<int> agent_region, object_region, grasp;
  bool operator==(const DiscreteState& other) const {
    return agent_region == other.agent_region && object_region == other.object_region && grasp == other.grasp;
  }
  bool operator!=(const DiscreteState& other) const { return !(*this == other); }
};

/// One agent's part of a round. Agents, regions and objects are indices into the lists of the
/// scenario or planning problem the round belongs to.
struct Action {
  ActionType type = ActionType::kIdle;
  int agent = -1;
  int object = -1;  ///< transport, grasp, release
  int from = -1;    ///< region at the round's start
  int to = -1;      ///< region at the round's end (== from for grasp, release, idle)
  bool operator==(const Action& o) const {
    return type == o.type && agent == o.agent && object == o.object && from == o.from && to == o.to;
  }
  bool operator!=(const Action& o) const { return !(*this == o); }
};

/// One synchronized round: exactly one action per agent, in agent order (Def. 7 (iii)).
using Round = std::vector<Action>;

/// Somebody changes region in `round` (a motion round, executed under the navigation function).
bool has_motion(const Round& round);

/// The names that states and rounds index into, for messages and descriptions, and the two numbers
/// of the capacity rule that states and rounds obey.
struct DiscreteNames {
  std::vector<std::string> regions, agents, objects;
  /// region_capacity[k]: how many agents may stand in region k at once; empty means 1 everywhere
  /// (Def. 7 (i): one agent per region). Objects stay at most one per region.
  std::vector<int> region_capacity;
  /// object_carriers[j]: how many agents hold object j together; empty means 1 for every object.
  std::vector<int> object_carriers;

  int capacity(int region) const { return region_capacity.empty() ? 1 : region_capacity[region]; }
  int carriers(int object) const { return object_carriers.empty() ? 1 : object_carriers[object]; }
};

/// The state after `round` from `state` (Def. 7 (iii) with the frame axioms: whoever does not act
/// keeps its region and grasp, objects nobody carries stay put). `round` must be valid (check_round).
DiscreteState apply_round(const DiscreteState& state, const Round& round);

/// Checks that `state` is a state of the TS (Def. 7 (i) with the capacity rule): every region holds
/// at most its capacity of agents and at most one object, and every object is either free or held by
/// exactly its number of carriers, all in its region. Returns "" when it is, else the reason.
std::string check_state(const DiscreteNames& names, const DiscreteState& state);

/// Checks `round` against `state` (the TS rules of docs/planning.md): one action per agent in agent
/// order, each starting where its agent is; goto only empty-handed, transport only of the object
/// held, grasp of a free co-located object by free agents, release of the object held; the carriers
/// of one object grasp it in the same round, and its holders transport it to one region, release it
/// or idle all together; afterwards every region holds at most its capacity of agents and at most one
/// object. Returns "" when valid, else the reason in `names`' words.
std::string check_round(const DiscreteNames& names, const DiscreteState& state, const Round& round);

/// The per-agent actions that take `from` to `to` (a state pair determines them uniquely). Does not
/// check that the pair is a transition; check_round does.
Round round_between(const DiscreteState& from, const DiscreteState& to);

/// One action in words: "goto pi2->pi1", "transport o1 pi1->pi2", "grasp o1 in pi3", "idle in pi1".
std::string describe_action(const DiscreteNames& names, const Action& action);
/// A round in words: "a1 transport o1 pi1->pi2, a2 goto pi2->pi1" (idle agents left out; "(all
/// idle)" when nobody acts); a joint action of an object's carriers once, naming all its holders:
/// "a1+a2 grasp bar in pi1".
std::string describe_round(const DiscreteNames& names, const Round& round);

}  // namespace ferry
