#pragma once
// Rounds as JSON objects, the form shared by plan.json (`rounds`), the trajectory sidecar and the
// verifier's report: {"a1": {"type": "transport", "object": "o1", "from": "pi1", "to": "pi2"}, …}.
#include <string>

#include "scenario/scenario.h"

namespace ferry::scenario {

/// "a1 transport o1 pi1->pi2, a2 goto pi2->pi1, a3 grasp o1 in pi3" (idle agents left out;
/// "(all idle)" when nobody acts).
std::string describe_round(const Scenario& scenario, const Round& round);

/// The round as a JSON object text, one entry per agent (idle agents included).
std::string round_to_json_text(const Scenario& scenario, const Round& round);
/// Parses a round object (agents not named are idle) and checks it against `state` with
/// check_round. Throws ferry::InputError prefixed with `where` on unknown names, types or an
/// inconsistent round.
Round round_from_json_text(const Scenario& scenario, const std::string& json_text, const DiscreteState& state,
                           const std::string& where);

}  // namespace ferry::scenario
