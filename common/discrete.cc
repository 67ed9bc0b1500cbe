#include "common/discrete.h"

#include <set>

namespace ferry {

namespace {

constexpr ActionType kAllActionTypes[] = {ActionType::kGoto, ActionType::kTransport, ActionType::kGrasp, ActionType::kRelease,
                                          ActionType::kIdle};

// An index's name, "?" for one outside the list (a round that check_round would reject).
const std::string& name_of(const std::vector<std::string>& names, int index) {
  static const std::string unknown = "?";
  return index >= 0 && index < static_cast<int>(names.size()) ? names[index] : unknown;
}

}  // namespace

const char* action_name(ActionType type) {
  switch (type) {
    case ActionType::kGoto: return "goto";
    case ActionType::kTransport: return "transport";
    case ActionType::kGrasp: return "grasp";
    case ActionType::kRelease: return "release";
    case ActionType::kIdle: return "idle";
  }
  return "idle";
}

std::optional<ActionType> action_type_from_name(const std::string& name) {
  for (ActionType type : kAllActionTypes)
    if (name == action_name(type)) return type;
  return std::nullopt;
}

bool changes_region(ActionType type) { return type == ActionType::kGoto || type == ActionType::kTransport; }

bool has_motion(const Round& round) {
  for (const Action& a : round)
    if (changes_region(a.type)) return true;
  return false;
}

DiscreteState apply_round(const DiscreteState& state, const Round& round) {
  DiscreteState next = state;
  for (const Action& action : round) {
    switch (action.type) {
      case ActionType::kGoto: next.agent_region[action.agent] = action.to; break;
      case ActionType::kTransport:
        next.agent_region[action.agent] = action.to;
        next.object_region[action.object] = action.to;
        break;
      case ActionType::kGrasp: next.grasp[action.agent] = action.object; break;
      case ActionType::kRelease: next.grasp[action.agent] = -1; break;
      case ActionType::kIdle: break;
    }
  }
  return next;
}

std::string check_round(const DiscreteNames& names, const DiscreteState& state, const Round& round) {
  const auto region = [&](int k) { return name_of(names.regions, k); };
  const auto object = [&](int j) { return name_of(names.objects, j); };
  if (round.size() != names.agents.size())
    return "a round needs one action per agent (" + std::to_string(names.agents.size()) + "), got " + std::to_string(round.size());
  std::set<int> grasped_this_round;
  for (std::size_t i = 0; i < round.size(); ++i) {
    const Action& a = round[i];
    const std::string& who = names.agents[i];
    if (a.agent != static_cast<int>(i)) return "actions must be in agent order";
    if (a.from != state.agent_region[i]) return who + " is in " + region(state.agent_region[i]) + ", not in " + region(a.from);
    const bool moves = changes_region(a.type);
    if (moves && (a.to < 0 || a.to >= static_cast<int>(names.regions.size()))) return who + ": unknown goal region";
    if (moves && a.to == a.from) return who + ": " + action_name(a.type) + " to the region it is already in";
    if (!moves && a.to != a.from) return who + ": " + action_name(a.type) + " cannot change region";
    const bool needs_object = a.type == ActionType::kTransport || a.type == ActionType::kGrasp || a.type == ActionType::kRelease;
    if (needs_object && (a.object < 0 || a.object >= static_cast<int>(names.objects.size()))) return who + ": unknown object";
    const int held = state.grasp[i];
    switch (a.type) {
      case ActionType::kGoto:
        if (held >= 0) return who + " holds " + object(held) + ": it must transport or release it, not goto (Def. 7 (1))";
        break;
      case ActionType::kTransport:
        if (held != a.object) return who + " does not hold " + object(a.object) + ": transport needs a grasp (Def. 5, Def. 7 (2))";
        break;
      case ActionType::kGrasp: {
        if (held >= 0) return who + " already holds " + object(held) + " (one object per agent)";
        if (state.object_region[a.object] != a.from)
          return who + " (in " + region(a.from) + ") cannot grasp " + object(a.object) + " (in " + region(state.object_region[a.object]) +
                 "): a grasp needs co-location (Def. 4)";
        for (std::size_t m = 0; m < state.grasp.size(); ++m)
          if (state.grasp[m] == a.object) return object(a.object) + " is already held by " + names.agents[m];
        if (!grasped_this_round.insert(a.object).second) return object(a.object) + " grasped by two agents in one round";
        break;
      }
      case ActionType::kRelease:
        if (held != a.object) return who + " does not hold " + object(a.object) + ": nothing to release";
        break;
      case ActionType::kIdle: break;
    }
  }
  const DiscreteState next = apply_round(state, round);
  for (std::size_t i = 0; i < next.agent_region.size(); ++i)
    for (std::size_t m = 0; m < i; ++m)
      if (next.agent_region[i] == next.agent_region[m])
        return names.agents[m] + " and " + names.agents[i] + " would both end in " + region(next.agent_region[i]) +
               " (at most one agent per region, Def. 7 (i))";
  for (std::size_t j = 0; j < next.object_region.size(); ++j)
    for (std::size_t m = 0; m < j; ++m)
      if (next.object_region[j] == next.object_region[m])
        return object(m) + " and " + object(j) + " would both end in " + region(next.object_region[j]) +
               " (at most one object per region, Def. 7 (i))";
  return "";
}

Round round_between(const DiscreteState& from, const DiscreteState& to) {
  Round round(from.agent_region.size());
  for (std::size_t i = 0; i < round.size(); ++i) {
    Action& a = round[i];
    a.agent = static_cast<int>(i);
    a.from = from.agent_region[i];
    a.to = to.agent_region[i];
    if (a.from != a.to) {
      a.type = from.grasp[i] >= 0 ? ActionType::kTransport : ActionType::kGoto;
      a.object = from.grasp[i];
    } else if (from.grasp[i] < 0 && to.grasp[i] >= 0) {
      a.type = ActionType::kGrasp;
      a.object = to.grasp[i];
    } else if (from.grasp[i] >= 0 && to.grasp[i] < 0) {
      a.type = ActionType::kRelease;
      a.object = from.grasp[i];
    }
  }
  return round;
}

std::string describe_action(const DiscreteNames& names, const Action& a) {
  std::string text = action_name(a.type);
  if (a.object >= 0) text += " " + name_of(names.objects, a.object);
  if (changes_region(a.type)) return text + " " + name_of(names.regions, a.from) + "->" + name_of(names.regions, a.to);
  return text + " in " + name_of(names.regions, a.from);
}

std::string describe_round(const DiscreteNames& names, const Round& round) {
  std::string text;
  for (const Action& a : round) {
    if (a.type == ActionType::kIdle) continue;
    text += (text.empty() ? "" : ", ") + name_of(names.agents, a.agent) + " " + describe_action(names, a);
  }
  return text.empty() ? "(all idle)" : text;
}

}  // namespace ferry
