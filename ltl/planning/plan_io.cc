#include "ltl/planning/plan_io.h"

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "common/atomic_file.h"
#include "common/read_file.h"
#include "common/errors.h"
#include "common/json_fields.h"
#include "common/output_ownership.h"

namespace ferry::ltl {
namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kFormat = "ferry-plan-1";             // Def. 7 as in the paper
constexpr const char* kCooperativeFormat = "ferry-plan-2";  // with region capacities and carriers

bool is_cooperative(const PlanningProblem& problem) {
  for (int capacity : problem.region_capacity)
    if (capacity != 1) return true;
  for (const ObjectSpec& object : problem.objects)
    if (object.carriers != 1) return true;
  return false;
}

std::vector<std::string> agent_names(const PlanningProblem& problem) {
  std::vector<std::string> names;
  for (const AgentSpec& a : problem.agents) names.push_back(a.name);
  return names;
}
std::vector<std::string> object_names(const PlanningProblem& problem) {
  std::vector<std::string> names;
  for (const ObjectSpec& o : problem.objects) names.push_back(o.name);
  return names;
}

Json state_json(const DiscreteState& s, const std::vector<std::string>& regions, const std::vector<std::string>& agents,
                const std::vector<std::string>& objects) {
  Json state = Json::object();
  state["agents"] = Json::object();
  for (size_t i = 0; i < agents.size(); ++i) state["agents"][agents[i]] = regions[s.agent_region[i]];
  state["objects"] = Json::object();
  for (size_t j = 0; j < objects.size(); ++j) state["objects"][objects[j]] = regions[s.object_region[j]];
  state["grasps"] = Json::object();
  for (size_t i = 0; i < agents.size(); ++i)
    if (s.grasp[i] >= 0) state["grasps"][agents[i]] = objects[s.grasp[i]];
  return state;
}

Json round_json(const Round& round, const std::vector<std::string>& regions,
                const std::vector<std::string>& agents, const std::vector<std::string>& objects) {
  Json actions = Json::object();
  for (size_t i = 0; i < round.size(); ++i) {
    const Action& a = round[i];
    Json action = Json::object();
    action["type"] = action_name(a.type);
    if (a.object >= 0) action["object"] = objects[a.object];
    action["from"] = regions[a.from];
    action["to"] = regions[a.to];
    actions[agents[i]] = action;
  }
  return actions;
}

// Field access with located errors for the reader, plus plan.json's name lists.
class Reader : public JsonFields<Json> {
 public:
  using JsonFields<Json>::JsonFields;
  std::vector<std::string> names(const Json& value, const std::string& field) const {
    array(value, field);
    std::vector<std::string> result;
    std::set<std::string> seen;
    for (size_t i = 0; i < value.size(); ++i) {
      result.push_back(string(value[i], field + "[" + std::to_string(i) + "]"));
      if (!seen.insert(result.back()).second) fail(field, "name '" + echoed(result.back()) + "' appears twice");
    }
    return result;
  }
  int index_of(const std::vector<std::string>& names, const std::string& name, const std::string& field,
               const char* kind) const {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    fail(field, "unknown " + std::string(kind) + " '" + echoed(name) + "'");
  }
};

DiscreteState read_state(const Reader& in, const Json& value, const std::string& field, const PlanDocument& doc) {
  DiscreteState s;
  const Json& agents = in.member(value, "agents", field);
  const Json& objects = in.member(value, "objects", field);
  const Json& grasps = in.member(value, "grasps", field);
  s.agent_region.assign(doc.agents.size(), -1);
  s.object_region.assign(doc.objects.size(), -1);
  s.grasp.assign(doc.agents.size(), -1);
  for (size_t i = 0; i < doc.agents.size(); ++i) {
    const std::string f = field + ".agents." + doc.agents[i];
    s.agent_region[i] = in.index_of(doc.regions, in.string(in.member(agents, doc.agents[i], field + ".agents"), f), f, "region");
  }
  for (size_t j = 0; j < doc.objects.size(); ++j) {
    const std::string f = field + ".objects." + doc.objects[j];
    s.object_region[j] =
        in.index_of(doc.regions, in.string(in.member(objects, doc.objects[j], field + ".objects"), f), f, "region");
  }
  in.object(grasps, field + ".grasps");
  for (auto it = grasps.begin(); it != grasps.end(); ++it) {
    const std::string f = field + ".grasps." + it.key();
    const int agent = in.index_of(doc.agents, it.key(), f, "agent");
    s.grasp[agent] = in.index_of(doc.objects, in.string(it.value(), f), f, "object");
  }
  if (agents.size() != doc.agents.size()) in.fail(field + ".agents", "names an agent not in the agent list");
  if (objects.size() != doc.objects.size()) in.fail(field + ".objects", "names an object not in the object list");
  return s;
}

Round read_round(const Reader& in, const Json& value, const std::string& field, const PlanDocument& doc) {
  Round round(doc.agents.size());
  for (size_t i = 0; i < doc.agents.size(); ++i) {
    const std::string f = field + "." + doc.agents[i];
    const Json& action = in.member(value, doc.agents[i], field);
    Action& a = round[i];
    a.agent = static_cast<int>(i);
    const std::string type = in.string(in.member(action, "type", f), f + ".type");
    const std::optional<ActionType> known = action_type_from_name(type);
    if (!known) in.fail(f + ".type", "unknown action type '" + echoed(type) + "'");
    a.type = *known;
    a.from = in.index_of(doc.regions, in.string(in.member(action, "from", f), f + ".from"), f + ".from", "region");
    a.to = in.index_of(doc.regions, in.string(in.member(action, "to", f), f + ".to"), f + ".to", "region");
    if (action.contains("object"))
      a.object = in.index_of(doc.objects, in.string(action["object"], f + ".object"), f + ".object", "object");
  }
  return round;
}

}  // namespace

void plan_rounds(const Plan& plan, std::vector<Round>& prefix_rounds, std::vector<Round>& suffix_rounds) {
  prefix_rounds.clear();
  suffix_rounds.clear();
  if (plan.suffix.empty()) return;
  for (size_t i = 0; i < plan.prefix.size(); ++i)
    prefix_rounds.push_back(round_between(plan.prefix[i], i + 1 < plan.prefix.size() ? plan.prefix[i + 1] : plan.suffix[0]));
  for (size_t i = 0; i < plan.suffix.size(); ++i)
    suffix_rounds.push_back(round_between(plan.suffix[i], plan.suffix[(i + 1) % plan.suffix.size()]));
}

std::string plan_to_json(const PlanningProblem& problem, const Plan& plan, bool include_timing) {
  const std::vector<std::string> agents = agent_names(problem), objects = object_names(problem);
  const std::vector<std::string>& regions = problem.regions;
  Json root = Json::object();
  const bool cooperative = is_cooperative(problem);
  root["format"] = cooperative ? kCooperativeFormat : kFormat;
  root["status"] = status_name(plan.status);
  root["message"] = plan.message;
  root["formula"] = plan.formula;
  root["regions"] = regions;
  root["agents"] = agents;
  root["objects"] = objects;
  if (cooperative) {
    std::vector<int> capacity = problem.region_capacity, carriers;
    capacity.resize(regions.size(), 1);
    for (const ObjectSpec& object : problem.objects) carriers.push_back(object.carriers);
    root["region_capacity"] = capacity;
    root["carriers"] = carriers;
  }
  root["beta"] = plan.beta;
  root["cost"] = {{"prefix", plan.prefix_cost}, {"suffix", plan.suffix_cost}, {"total", plan.total_cost}};
  root["ts"] = {{"bound", plan.ts.bound},
                {"occupancy", plan.ts.occupancy},
                {"reachable", plan.ts.reachable},
                {"transitions", plan.ts.transitions},
                {"self_loops", plan.ts.self_loops}};
  root["automaton"] = {{"states", plan.automaton_states},
                       {"edges", plan.automaton_edges},
                       {"acceptance_sets", plan.acceptance_sets}};
  if (!plan.automaton_source.empty()) root["automaton"]["source"] = plan.automaton_source;
  root["product"] = {{"explored", plan.product_states}, {"search_nodes", plan.search_nodes}};
  root["prefix"] = Json::array();
  for (const DiscreteState& s : plan.prefix) root["prefix"].push_back(state_json(s, regions, agents, objects));
  root["suffix"] = Json::array();
  for (const DiscreteState& s : plan.suffix) root["suffix"].push_back(state_json(s, regions, agents, objects));
  std::vector<Round> prefix_rounds, suffix_rounds;
  plan_rounds(plan, prefix_rounds, suffix_rounds);
  root["suffix_start_round"] = prefix_rounds.size();
  root["rounds"] = Json::array();
  for (const Round& r : prefix_rounds)
    root["rounds"].push_back({{"part", "prefix"}, {"actions", round_json(r, regions, agents, objects)}});
  for (const Round& r : suffix_rounds)
    root["rounds"].push_back({{"part", "suffix"}, {"actions", round_json(r, regions, agents, objects)}});
  if (include_timing)
    root["timing"] = {{"translate", plan.timing.translate},
                      {"explore", plan.timing.explore},
                      {"search", plan.timing.search},
                      {"total", plan.timing.total}};
  return root.dump(2) + "\n";
}

void write_plan_json(const std::filesystem::path& path, const PlanningProblem& problem, const Plan& plan,
                     bool include_timing) {
  write_file_atomically(path, plan_to_json(problem, plan, include_timing));
}

PlanDocument parse_plan_json(const std::string& text, const std::string& source_name) {
  const Reader in(source_name);
  const Json root = in.parse(text);
  in.object(root, "(top level)");
  const std::string format = in.string(in.member(root, "format", "(top level)"), "format");
  const bool cooperative = format == kCooperativeFormat;
  if (format != kFormat && !cooperative)
    in.fail("format", "expected '" + std::string(kFormat) + "' or '" + kCooperativeFormat + "', got '" + echoed(format) + "'");
  PlanDocument doc;
  doc.regions = in.names(in.member(root, "regions", "(top level)"), "regions");
  doc.agents = in.names(in.member(root, "agents", "(top level)"), "agents");
  doc.objects = in.names(in.member(root, "objects", "(top level)"), "objects");
  // The capacity rule: in a ferry-plan-2 file one positive count per region and per object; a
  // ferry-plan-1 file has neither and means 1 everywhere (Def. 7).
  const auto counts = [&](const char* field, std::size_t size, const char* per) {
    std::vector<int> values(size, 1);
    if (!cooperative) {
      if (root.contains(field)) in.fail(field, "is a field of " + std::string(kCooperativeFormat) + ", not of " + kFormat);
      return values;
    }
    const Json& list = in.member(root, field, "(top level)");
    in.array(list, field);
    if (list.size() != size)
      in.fail(field, "has " + std::to_string(list.size()) + " entries, expected one per " + per + " (" + std::to_string(size) + ")");
    for (std::size_t k = 0; k < size; ++k) {
      const std::string f = std::string(field) + "[" + std::to_string(k) + "]";
      const std::uint64_t value = in.count(list[k], f);
      if (value < 1 || value > static_cast<std::uint64_t>(kMaxRegionCapacity))
        in.fail(f, "must be from 1 to " + std::to_string(kMaxRegionCapacity) + " (got " + std::to_string(value) + ")");
      values[k] = static_cast<int>(value);
    }
    return values;
  };
  doc.region_capacity = counts("region_capacity", doc.regions.size(), "region");
  doc.object_carriers = counts("carriers", doc.objects.size(), "object");
  const DiscreteNames rules{doc.regions, doc.agents, doc.objects, doc.region_capacity, doc.object_carriers};
  Plan& plan = doc.plan;
  const std::string status = in.string(in.member(root, "status", "(top level)"), "status");
  bool known = false;
  for (PlanStatus s : {PlanStatus::kSatisfied, PlanStatus::kUnsatisfiable, PlanStatus::kUnknownProposition,
                       PlanStatus::kBudgetExceeded})
    if (status == status_name(s)) {
      plan.status = s;
      known = true;
    }
  if (!known) in.fail("status", "unknown status '" + echoed(status) + "'");
  plan.message = in.string(in.member(root, "message", "(top level)"), "message");
  plan.formula = in.string(in.member(root, "formula", "(top level)"), "formula");
  plan.beta = in.number(in.member(root, "beta", "(top level)"), "beta");
  const Json& cost = in.member(root, "cost", "(top level)");
  plan.prefix_cost = in.number(in.member(cost, "prefix", "cost"), "cost.prefix");
  plan.suffix_cost = in.number(in.member(cost, "suffix", "cost"), "cost.suffix");
  plan.total_cost = in.number(in.member(cost, "total", "cost"), "cost.total");
  const Json& ts = in.member(root, "ts", "(top level)");
  plan.ts.bound = in.count(in.member(ts, "bound", "ts"), "ts.bound");
  plan.ts.occupancy = in.count(in.member(ts, "occupancy", "ts"), "ts.occupancy");
  plan.ts.reachable = in.count(in.member(ts, "reachable", "ts"), "ts.reachable");
  plan.ts.transitions = in.count(in.member(ts, "transitions", "ts"), "ts.transitions");
  plan.ts.self_loops = in.count(in.member(ts, "self_loops", "ts"), "ts.self_loops");
  const Json& automaton = in.member(root, "automaton", "(top level)");
  plan.automaton_states = in.small_count(in.member(automaton, "states", "automaton"), "automaton.states");
  plan.automaton_edges = in.small_count(in.member(automaton, "edges", "automaton"), "automaton.edges");
  plan.acceptance_sets = in.small_count(in.member(automaton, "acceptance_sets", "automaton"), "automaton.acceptance_sets");
  if (automaton.contains("source")) plan.automaton_source = in.string(automaton["source"], "automaton.source");
  const Json& product = in.member(root, "product", "(top level)");
  plan.product_states = in.count(in.member(product, "explored", "product"), "product.explored");
  plan.search_nodes = in.count(in.member(product, "search_nodes", "product"), "product.search_nodes");

  for (const char* part : {"prefix", "suffix"}) {
    const Json& states = in.member(root, part, "(top level)");
    in.array(states, part);
    for (size_t i = 0; i < states.size(); ++i) {
      const std::string field = std::string(part) + "[" + std::to_string(i) + "]";
      const DiscreteState state = read_state(in, states[i], field, doc);
      const std::string problem = check_state(rules, state);
      if (!problem.empty()) in.fail(field, problem);
      (std::string(part) == "prefix" ? plan.prefix : plan.suffix).push_back(state);
    }
  }
  if (plan.status == PlanStatus::kSatisfied && plan.suffix.empty()) in.fail("suffix", "a satisfied plan needs a suffix");
  if (plan.status != PlanStatus::kSatisfied && (!plan.prefix.empty() || !plan.suffix.empty()))
    in.fail("status", "'" + status + "' plan carries states");

  // The rounds must be exactly the projection of the states (the file says both; they must agree).
  std::vector<Round> expected_prefix, expected_suffix;
  plan_rounds(plan, expected_prefix, expected_suffix);
  const Json& rounds = in.member(root, "rounds", "(top level)");
  in.array(rounds, "rounds");
  const std::uint64_t suffix_start = in.count(in.member(root, "suffix_start_round", "(top level)"), "suffix_start_round");
  if (suffix_start != expected_prefix.size())
    in.fail("suffix_start_round", "is " + std::to_string(suffix_start) + " but the prefix has " +
                                      std::to_string(expected_prefix.size()) + " rounds");
  if (rounds.size() != expected_prefix.size() + expected_suffix.size())
    in.fail("rounds", "has " + std::to_string(rounds.size()) + " entries, the states give " +
                          std::to_string(expected_prefix.size() + expected_suffix.size()));
  for (size_t r = 0; r < rounds.size(); ++r) {
    const std::string field = "rounds[" + std::to_string(r) + "]";
    const bool in_prefix = r < expected_prefix.size();
    const std::string part = in.string(in.member(rounds[r], "part", field), field + ".part");
    if (part != (in_prefix ? "prefix" : "suffix"))
      in.fail(field + ".part", "expected '" + std::string(in_prefix ? "prefix" : "suffix") + "', got '" + echoed(part) + "'");
    Round round = read_round(in, in.member(rounds[r], "actions", field), field + ".actions", doc);
    const Round& expected = in_prefix ? expected_prefix[r] : expected_suffix[r - expected_prefix.size()];
    if (!(round == expected)) in.fail(field, "does not take its state to the next one");
    const DiscreteState& before = in_prefix ? plan.prefix[r] : plan.suffix[r - expected_prefix.size()];
    const std::string problem = check_round(rules, before, round);
    if (!problem.empty()) in.fail(field, problem);
    (in_prefix ? doc.prefix_rounds : doc.suffix_rounds).push_back(std::move(round));
  }
  if (root.contains("timing")) {
    const Json& timing = root["timing"];
    doc.has_timing = true;
    plan.timing.translate = in.number(in.member(timing, "translate", "timing"), "timing.translate");
    plan.timing.explore = in.number(in.member(timing, "explore", "timing"), "timing.explore");
    plan.timing.search = in.number(in.member(timing, "search", "timing"), "timing.search");
    plan.timing.total = in.number(in.member(timing, "total", "timing"), "timing.total");
  }
  return doc;
}

PlanDocument read_plan_json(const std::filesystem::path& path) {
  return parse_plan_json(read_input_file(path, "plan", kMaxTextInputBytes), path.string());
}

std::string transition_system_dot(const PlanningProblem& problem, const Plan* plan) {
  // A TS within the DOT limits needs a few MiB: a tighter memory budget stops a huge one early.
  PlanningProblem bounded = problem;
  bounded.limits.max_memory_bytes = std::min<std::uint64_t>(problem.limits.max_memory_bytes, std::uint64_t{64} << 20);
  TransitionSystem ts = transition_system_for(bounded);
  auto too_large = [&](const std::string& size) {
    return "the transition system is too large for a DOT graph: " + size + " (at most " + std::to_string(kMaxDotStates) +
           " states and " + std::to_string(kMaxDotTransitions) + " transitions)";
  };
  TsCounts counts;
  try {
    counts = ts.counts();
  } catch (const BudgetExceeded& exceeded) {
    throw InputError(too_large(std::string(exceeded.what()) + " while exploring it, at " + std::to_string(ts.num_discovered()) + " states"));
  }
  require_input(counts.reachable <= static_cast<std::uint64_t>(kMaxDotStates) && counts.transitions <= kMaxDotTransitions,
                too_large(std::to_string(counts.reachable) + " states, " + std::to_string(counts.transitions) + " transitions"));
  const int n = static_cast<int>(counts.reachable);
  auto label = [&](int id) {
    const DiscreteState s = ts.state(id);
    std::string text = "(";
    for (int r : s.agent_region) text += problem.regions[r] + ", ";
    for (int r : s.object_region) text += problem.regions[r] + ", ";
    for (size_t i = 0; i < s.grasp.size(); ++i)
      text += "AG" + std::to_string(i + 1) + "," + std::to_string(s.grasp[i] + 1) + (i + 1 < s.grasp.size() ? ", " : "");
    if (text.size() > 1 && text.substr(text.size() - 2) == ", ") text.resize(text.size() - 2);
    return text + ")";
  };
  auto quoted = [](const std::string& text) {
    std::string out = "\"";
    for (char c : text) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return out + "\"";
  };

  // Plan states and edges, with the round numbers that use each edge (prefix rounds first).
  std::set<int> plan_states;
  std::map<std::pair<int, int>, std::string> plan_edges;
  if (plan && plan->status == PlanStatus::kSatisfied) {
    std::vector<int> run;
    for (const DiscreteState& s : plan->prefix) run.push_back(*ts.find(s));
    for (const DiscreteState& s : plan->suffix) run.push_back(*ts.find(s));
    run.push_back(*ts.find(plan->suffix.front()));
    for (size_t r = 0; r + 1 < run.size(); ++r) {
      plan_states.insert(run[r]);
      std::string& names = plan_edges[{run[r], run[r + 1]}];
      const bool suffix = r >= plan->prefix.size();
      names += (names.empty() ? "" : ",") + std::string(suffix ? "s" : "p") +
               std::to_string(suffix ? r - plan->prefix.size() : r);
    }
  }

  std::ostringstream dot;
  dot << "// " << kWrittenByFerry << ": the transition system of Def. 7 (reachable part; all-idle self-loops omitted unless planned).\n"
      << "// Thick blue: the plan; edge labels p<i> / s<i> are prefix / suffix rounds.\n"
      << "digraph ts {\n  node [shape=box, fontname=\"Helvetica\"];\n";
  for (int s = 0; s < n; ++s) {
    dot << "  s" << s << " [label=" << quoted(label(s));
    if (s == ts.initial_state()) dot << ", style=filled, fillcolor=\"#b8e0b0\"";
    if (plan_states.count(s)) dot << ", color=\"#1f4fbf\", penwidth=3";
    dot << "];\n";
  }
  for (int s = 0; s < n; ++s)
    for (std::uint32_t t : ts.successors(s)) {
      if (static_cast<int>(t) == s && !plan_edges.count({s, s})) continue;  // idle, unless the plan idles
      dot << "  s" << s << " -> s" << t;
      auto it = plan_edges.find({s, static_cast<int>(t)});
      if (it != plan_edges.end()) dot << " [color=\"#1f4fbf\", penwidth=3, label=" << quoted(it->second) << "]";
      dot << ";\n";
    }
  dot << "}\n";
  return dot.str();
}

}  // namespace ferry::ltl
