#pragma once
// The five kinds of per-agent action in a round (Def. 7 (iii) cases (1)–(4), plus idling). One enum
// for the planner (ltl/), the scenario's explicit rounds (scenario/) and everything that executes or
// judges them, so that a plan's round becomes a scenario round without translation.

namespace ferry {

enum class ActionType { kGoto, kTransport, kGrasp, kRelease, kIdle };

/// "goto", "transport", "grasp", "release", "idle": the names used in scenario files and plan.json.
const char* action_name(ActionType type);

}  // namespace ferry
