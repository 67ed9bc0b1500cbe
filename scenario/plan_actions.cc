#include "scenario/plan_actions.h"

#include <nlohmann/json.hpp>

#include "common/echoed_json.h"
#include "common/errors.h"

namespace ferry::scenario {
using nlohmann::json;

std::string describe_round(const Scenario& s, const Round& round) {
  std::string text;
  for (const Action& a : round) {
    if (a.type == ActionType::kIdle) continue;
    std::string item = s.agents.at(a.agent).name + " " + action_name(a.type);
    if (a.object >= 0) item += " " + s.objects.at(a.object).name;
    const bool moves = a.type == ActionType::kGoto || a.type == ActionType::kTransport;
    item += moves ? " " + s.regions.at(a.from).name + "->" + s.regions.at(a.to).name : " in " + s.regions.at(a.from).name;
    text += (text.empty() ? "" : ", ") + item;
  }
  return text.empty() ? "(all idle)" : text;
}

std::string round_to_json_text(const Scenario& s, const Round& round) {
  json out = json::object();
  for (const Action& a : round) {
    json entry = {{"type", action_name(a.type)}, {"from", s.regions.at(a.from).name}, {"to", s.regions.at(a.to).name}};
    if (a.object >= 0) entry["object"] = s.objects.at(a.object).name;
    out[s.agents.at(a.agent).name] = entry;
  }
  return out.dump();
}

Round round_from_json_text(const Scenario& s, const std::string& json_text, const DiscreteState& state, const std::string& where) {
  json in;
  try {
    in = json::parse(json_text);
  } catch (const json::exception& e) {
    throw InputError(where + ": not valid JSON (" + json_error_text(e) + ")");
  }
  require_input(in.is_object(), where + ": a round must be an object of agent actions");
  Round round(s.agents.size());
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    round[i].agent = static_cast<int>(i);
    round[i].from = round[i].to = state.agent_region[i];
  }
  for (auto it = in.begin(); it != in.end(); ++it) {
    const std::string field = where + "." + echoed(it.key());
    const int i = s.agent_index(it.key());
    require_input(i >= 0, field + ": unknown agent '" + echoed(it.key()) + "'");
    const json& entry = it.value();
    require_input(entry.is_object() && entry.contains("type") && entry["type"].is_string(),
                  field + ": an action needs a \"type\" (goto, transport, grasp, release, idle)");
    const std::string type = entry["type"].get<std::string>();
    Action& a = round[i];
    auto name_field = [&](const char* key) {
      require_input(entry.contains(key) && entry[key].is_string(), field + "." + key + ": missing or not a name");
      return entry[key].get<std::string>();
    };
    auto region_field = [&](const char* key) {
      const std::string name = name_field(key);
      const int k = s.region_index(name);
      require_input(k >= 0, field + "." + key + ": unknown region '" + echoed(name) + "'");
      return k;
    };
    if (type == "goto") a.type = ActionType::kGoto;
    else if (type == "transport") a.type = ActionType::kTransport;
    else if (type == "grasp") a.type = ActionType::kGrasp;
    else if (type == "release") a.type = ActionType::kRelease;
    else if (type == "idle") a.type = ActionType::kIdle;
    else throw InputError(field + ".type: unknown action type '" + echoed(type) + "'");
    if (entry.contains("from")) a.from = region_field("from");
    a.to = entry.contains("to") ? region_field("to") : a.from;
    if (a.type == ActionType::kTransport || a.type == ActionType::kGrasp || a.type == ActionType::kRelease) {
      const std::string object = name_field("object");
      a.object = s.object_index(object);
      require_input(a.object >= 0, field + ".object: unknown object '" + echoed(object) + "'");
    }
  }
  const std::string problem = check_round(s, state, round);
  require_input(problem.empty(), where + ": " + problem);
  return round;
}

}  // namespace ferry::scenario
