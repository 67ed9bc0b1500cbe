#include "common/discrete.h"

#include <algorithm>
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

std::string check_state(const DiscreteNames& names, const DiscreteState& state) {
  const auto region = [&](int k) { return name_of(names.regions, k); };
  const int K = static_cast<int>(names.regions.size());
  std::vector<int> agents_in(K, 0);
  for (std::size_t i = 0; i < state.agent_region.size(); ++i) {
    const int k = state.agent_region[i];
    if (k < 0 || k >= K) return names.agents[i] + " is in no known region";
    if (++agents_in[k] > names.capacity(k))
      return region(k) + " holds more agents than its capacity " + std::to_string(names.capacity(k)) + " (capacity rule, Def. 7 (i))";
  }
  std::vector<int> objects_in(K, 0);
  for (std::size_t j = 0; j < state.object_region.size(); ++j) {
    const int k = state.object_region[j];
    if (k < 0 || k >= K) return names.objects[j] + " is in no known region";
    if (++objects_in[k] > 1) return region(k) + " holds two objects (at most one object per region, Def. 7 (i))";
  }
  std::vector<int> holders(state.object_region.size(), 0);
  for (std::size_t i = 0; i < state.grasp.size(); ++i) {
    const int j = state.grasp[i];
    if (j < 0) continue;
    if (j >= static_cast<int>(state.object_region.size())) return names.agents[i] + " holds an unknown object";
    if (state.agent_region[i] != state.object_region[j])
      return names.agents[i] + " (in " + region(state.agent_region[i]) + ") holds " + names.objects[j] + " (in " +
             region(state.object_region[j]) + "): a grasp needs co-location (Def. 4)";
    ++holders[j];
  }
  for (std::size_t j = 0; j < holders.size(); ++j)
    if (holders[j] != 0 && holders[j] != names.carriers(static_cast<int>(j)))
      return names.objects[j] + " is held by " + std::to_string(holders[j]) + " agents, it takes " +
             std::to_string(names.carriers(static_cast<int>(j))) + " carriers (held by all of them or by none)";
  return "";
}

std::string check_round(const DiscreteNames& names, const DiscreteState& state, const Round& round) {
  const auto region = [&](int k) { return name_of(names.regions, k); };
  const auto object = [&](int j) { return name_of(names.objects, j); };
  if (round.size() != names.agents.size())
    return "a round needs one action per agent (" + std::to_string(names.agents.size()) + "), got " + std::to_string(round.size());
  std::vector<int> grasping(names.objects.size(), 0);  // agents grasping each object in this round
  std::vector<int> first_holder(names.objects.size(), -1);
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
        if (++grasping[a.object] > names.carriers(a.object))
          return names.carriers(a.object) == 1 ? object(a.object) + " grasped by two agents in one round"
                                               : object(a.object) + " grasped by more than its " +
                                                     std::to_string(names.carriers(a.object)) + " carriers in one round";
        break;
      }
      case ActionType::kRelease:
        if (held != a.object) return who + " does not hold " + object(a.object) + ": nothing to release";
        break;
      case ActionType::kIdle: break;
    }
    // The holders of one object act as one: the same action, to the same region.
    if (held >= 0) {
      int& first = first_holder[held];
      if (first < 0) {
        first = static_cast<int>(i);
      } else if (round[first].type != a.type || round[first].to != a.to) {
        return names.agents[first] + " and " + who + " hold " + object(held) +
               " together: they transport it to one region, release it or idle together (" + describe_action(names, round[first]) +
               " vs " + describe_action(names, a) + ")";
      }
    }
  }
  for (std::size_t j = 0; j < grasping.size(); ++j)
    if (grasping[j] != 0 && grasping[j] != names.carriers(static_cast<int>(j)))
      return object(static_cast<int>(j)) + " takes " + std::to_string(names.carriers(static_cast<int>(j))) + " carriers, " +
             std::to_string(grasping[j]) + " grasp it in this round (its carriers grasp it together)";
  const DiscreteState next = apply_round(state, round);
  std::vector<int> first_in(names.regions.size(), -1), agents_in(names.regions.size(), 0);
  for (std::size_t i = 0; i < next.agent_region.size(); ++i) {
    const int k = next.agent_region[i];
    if (first_in[k] < 0) first_in[k] = static_cast<int>(i);
    if (++agents_in[k] <= names.capacity(k)) continue;
    if (names.capacity(k) == 1)
      return names.agents[first_in[k]] + " and " + names.agents[i] + " would both end in " + region(k) +
             " (at most one agent per region, Def. 7 (i))";
    return std::to_string(agents_in[k]) + " agents would end in " + region(k) + ", its capacity is " +
           std::to_string(names.capacity(k)) + " (capacity rule)";
  }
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
  for (std::size_t i = 0; i < round.size(); ++i) {
    const Action& a = round[i];
    if (a.type == ActionType::kIdle) continue;
    // A joint action (the carriers of one object grasping, transporting or releasing it together) is
    // one: "a1+a2 grasp bar in pi1", written at its first holder.
    const auto joint = [&](const Action& other) { return a.object >= 0 && other.type == a.type && other.object == a.object && other.to == a.to; };
    if (std::any_of(round.begin(), round.begin() + static_cast<std::ptrdiff_t>(i), joint)) continue;
    std::string holders = name_of(names.agents, a.agent);
    for (std::size_t k = i + 1; k < round.size(); ++k)
      if (joint(round[k])) holders += "+" + name_of(names.agents, round[k].agent);
    text += (text.empty() ? "" : ", ") + holders + " " + describe_action(names, a);
  }
  return text.empty() ? "(all idle)" : text;
}

}  // namespace ferry
