#include "scenario/internal/round_json.h"

namespace ferry::scenario::internal {
using nlohmann::json;

json round_json(const Scenario& s, const Round& round) {
  json out = json::object();
  for (const Action& a : round) {
    json entry = {{"type", action_name(a.type)}, {"from", s.regions.at(a.from).name}, {"to", s.regions.at(a.to).name}};
    if (a.object >= 0) entry["object"] = s.objects.at(a.object).name;
    out[s.agents.at(a.agent).name] = entry;
  }
  return out;
}

Round read_round_json(const JsonFields<json>& in, const json& value, const std::string& field, const Scenario& s,
                      const DiscreteState& state) {
  in.object(value, field);
  Round round(s.agents.size());
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    round[i].agent = static_cast<int>(i);
    round[i].from = round[i].to = state.agent_region[i];
  }
  for (auto it = value.begin(); it != value.end(); ++it) {
    const std::string entry_field = JsonFields<json>::path(field, it.key());
    const json& entry = it.value();
    // Every member of an action is a name (type, object, from, to; others are ignored).
    for (auto member = in.object(entry, entry_field).begin(); member != entry.end(); ++member)
      in.string(member.value(), JsonFields<json>::path(entry_field, member.key()));
    const int i = s.agent_index(it.key());
    if (i < 0) in.fail(entry_field, "unknown agent '" + echoed(it.key()) + "'");
    const auto name = [&](const char* key) { return in.string(in.member(entry, key, entry_field), JsonFields<json>::path(entry_field, key)); };
    const auto region = [&](const char* key) {
      const std::string region_name = name(key);
      const int k = s.region_index(region_name);
      if (k < 0) in.fail(JsonFields<json>::path(entry_field, key), "unknown region '" + echoed(region_name) + "'");
      return k;
    };
    Action& a = round[i];
    const std::string type = name("type");
    const std::optional<ActionType> known = action_type_from_name(type);
    if (!known) in.fail(JsonFields<json>::path(entry_field, "type"), "unknown action type '" + echoed(type) + "' (goto, transport, grasp, release, idle)");
    a.type = *known;
    if (entry.contains("from")) a.from = region("from");
    a.to = entry.contains("to") ? region("to") : a.from;
    if (a.type == ActionType::kTransport || a.type == ActionType::kGrasp || a.type == ActionType::kRelease) {
      const std::string object = name("object");
      a.object = s.object_index(object);
      if (a.object < 0) in.fail(JsonFields<json>::path(entry_field, "object"), "unknown object '" + echoed(object) + "'");
    }
  }
  const std::string problem = check_round(s, state, round);
  if (!problem.empty()) in.fail(field, problem);
  return round;
}

}  // namespace ferry::scenario::internal
