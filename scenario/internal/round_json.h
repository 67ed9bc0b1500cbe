#pragma once
// Rounds as JSON objects, the form of plan.json's `rounds` and the trajectory sidecar's `actions`:
// {"a1": {"type": "transport", "object": "o1", "from": "pi1", "to": "pi2"}, …}. Read and written as
// values inside scenario/ (no text in between), with JsonFields' field-named messages.
#include <nlohmann/json.hpp>

#include <string>

#include "common/json_fields.h"
#include "scenario/scenario.h"

namespace ferry::scenario::internal {

/// The round as a JSON object, one entry per agent (idle agents included).
nlohmann::json round_json(const Scenario& scenario, const Round& round);

/// Reads the round object `value` at `field` (agents not named are idle) and checks it against
/// `state` with check_round. Throws InputError "SOURCE: FIELD.AGENT...: problem" on unknown names or
/// types and "SOURCE: FIELD: reason" on a round the rules reject.
Round read_round_json(const JsonFields<nlohmann::json>& in, const nlohmann::json& value, const std::string& field,
                      const Scenario& scenario, const DiscreteState& state);

}  // namespace ferry::scenario::internal
