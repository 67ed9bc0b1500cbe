#pragma once
// Rounds in words, in a scenario's names (the JSON form of rounds is scenario/internal/round_json.h).
#include <string>

#include "scenario/scenario.h"

namespace ferry::scenario {

/// ferry::describe_round in the scenario's names: "a1 transport o1 pi1->pi2, a2 goto pi2->pi1, a3
/// grasp o1 in pi3" (idle agents left out; "(all idle)" when nobody acts).
std::string describe_round(const Scenario& scenario, const Round& round);

}  // namespace ferry::scenario
