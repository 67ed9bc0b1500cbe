#include "viz/ts_graph.h"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/count_text.h"
#include "common/read_file.h"
#include "common/errors.h"
#include "ltl/planning/plan_io.h"
#include "ltl/planning/transition_system.h"
#include "viz/internal/signature.h"

namespace ferry::viz {
namespace {

// cgraph's API takes mutable C strings; these hold copies alive for the call.
struct CString {
  std::vector<char> chars;
  explicit CString(const std::string& s) : chars(s.begin(), s.end()) { chars.push_back('\0'); }
  char* get() { return chars.data(); }
};

void set(void* object, const std::string& name, const std::string& value) {
  CString n(name), v(value), empty("");
  agsafeset(object, n.get(), v.get(), empty.get());
}

std::string get(void* object, const std::string& name) {
  CString n(name);
  const char* value = agget(object, n.get());
  return value == nullptr ? std::string() : std::string(value);
}

// Whether `word` is one of the words of `value` separated by spaces, commas or semicolons.
bool has_flag(const std::string& value, const std::string& word) {
  std::size_t start = 0;
  while (start <= value.size()) {
    const std::size_t end = std::min(value.find_first_of(" ,;", start), value.size());
    if (value.compare(start, end - start, word) == 0) return true;
    start = end + 1;
  }
  return false;
}

// Which part of the plan an edge is a round of: planner round names p<i> / s<i> in its label, or
// an explicit plan attribute.
struct PlanRole {
  bool prefix = false, cycle = false;
};
PlanRole plan_role(Agedge_t* edge) {
  const std::string plan = get(edge, "plan");
  const std::string label = get(edge, "label");
  PlanRole role{has_flag(plan, "prefix"), has_flag(plan, "cycle")};
  static const std::regex round_names(R"([ps]\d+(,[ps]\d+)*)"), prefix_round(R"((^|,)p\d)"), cycle_round(R"((^|,)s\d)");
  if (std::regex_match(label, round_names)) {
    role.prefix = role.prefix || std::regex_search(label, prefix_round);
    role.cycle = role.cycle || std::regex_search(label, cycle_round);
  }
  return role;
}

// "(pi1, pi2, pi1, AG1,0, AG2,0)" → "(π1, π2, π1, AG₁,₀, AG₂,₀)": the paper's notation, when the
// label uses the plain spelling. Other labels pass unchanged.
std::string paper_notation(std::string label) {
  static const std::regex region(R"(\bpi(\d+))"), grasp(R"(\bAG_?(\d+),(\d+))");
  label = std::regex_replace(label, region, "\xCF\x80$1");
  static const char* subscripts[] = {"\xE2\x82\x80", "\xE2\x82\x81", "\xE2\x82\x82", "\xE2\x82\x83", "\xE2\x82\x84",
                                     "\xE2\x82\x85", "\xE2\x82\x86", "\xE2\x82\x87", "\xE2\x82\x88", "\xE2\x82\x89"};
  std::smatch match;
  std::string out;
  while (std::regex_search(label, match, grasp)) {
    out += match.prefix().str() + "AG";
    for (char c : match[1].str()) out += subscripts[c - '0'];
    out += ",";
    for (char c : match[2].str()) out += subscripts[c - '0'];
    label = match.suffix().str();
  }
  return out + label;
}

// Graphviz reports parse errors through a callback (in pieces: "Error: ", then the text), then may
// still return a (partial) graph: the start of the messages is kept, and any error refuses the input.
std::string& graphviz_errors() {
  static std::string text;
  return text;
}
int keep_graphviz_error(char* message) {
  std::string& text = graphviz_errors();
  if (text.size() < 200) text += message;
  return 0;
}

// agmemread with errors captured instead of printed.
Agraph_t* parse_dot(const std::string& text, const std::string& dot_name) {
  graphviz_errors().clear();
  agreseterrors();
  const agusererrf previous = agseterrf(keep_graphviz_error);
  Agraph_t* graph = agmemread(text.c_str());
  agseterrf(previous);
  std::string error = graphviz_errors();
  if (graph != nullptr && agerrors() == 0) return graph;
  if (graph != nullptr) agclose(graph);
  error = error.substr(0, std::min(error.find('\n'), std::size_t{200}));  // one line, not an echo of the input
  throw InputError(dot_name + ": not a DOT graph (Graphviz: " + (error.empty() ? "no graph found" : error) + ")");
}

const char* const kTransitionSystemTitle =
    "Transition system (Def. 7)\\ngreen = initial state, red = unreachable, blue = plan prefix, orange = plan cycle";

const char* kPrefixColor = "#1f5fbf";
const char* kCycleColor = "#e07b00";

// "p2: a1+a2 grasp bar in pi1": a plan edge's round names (ltl::transition_system_dot's "p<i>" /
// "s<i>", all rounds of one transition doing the same) and that transition's actions, a joint action
// of several holders as one (describe_round).
std::string plan_edge_label(const std::string& round_names, const DiscreteNames& names, const Round& round) {
  return paper_notation(round_names + ": " + describe_round(names, round));
}

// Every plan edge of `g` labelled with its round's actions from `plan` (plan_edge_label).
void label_plan_edges(Agraph_t* g, const ltl::PlanDocument& plan) {
  const DiscreteNames names{plan.regions, plan.agents, plan.objects, plan.region_capacity, plan.object_carriers};
  static const std::regex first_round(R"(^([ps])(\d+))");
  for (Agnode_t* node = agfstnode(g); node != nullptr; node = agnxtnode(g, node)) {
    for (Agedge_t* edge = agfstout(g, node); edge != nullptr; edge = agnxtout(g, edge)) {
      const PlanRole role = plan_role(edge);
      std::smatch match;
      const std::string label = get(edge, "label");
      if (!(role.prefix || role.cycle) || !std::regex_search(label, match, first_round)) continue;
      const std::vector<Round>& rounds = match[1] == "p" ? plan.prefix_rounds : plan.suffix_rounds;
      const std::size_t index = std::stoul(match[2]);
      if (index < rounds.size()) set(edge, "label", plan_edge_label(label, names, rounds[index]));
    }
  }
}

// A parsed DOT graph of TS states, styled for Fig. 3 and ready for layout.
struct StyledGraph {
  std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> graph;
  TsGraphSummary summary;
};

// Parses and styles a DOT graph of TS states (see the header for what is read from it) under
// `title`, and checks it against `plan_path` when given; everything but the layout.
StyledGraph style_dot(const std::string& text, const std::string& dot_name, const std::filesystem::path& plan_path,
                      const std::string& title) {
  std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> graph(parse_dot(text, dot_name), agclose);
  Agraph_t* g = graph.get();
  // Graphviz's layout is superlinear and recursive: bound the graph before it runs.
  require_input(agnnodes(g) <= kMaxDrawnStates && agnedges(g) <= kMaxDrawnEdges,
                dot_name + ": " + grouped(static_cast<std::uint64_t>(agnnodes(g))) + " states and " + grouped(static_cast<std::uint64_t>(agnedges(g))) +
                    " edges are too many to draw (at most " + grouped(kMaxDrawnStates) + " states and " +
                    grouped(kMaxDrawnEdges) + " edges)");

  TsGraphSummary summary;
  set(g, "rankdir", "LR");
  set(g, "nodesep", "0.35");
  set(g, "ranksep", "0.6");
  set(g, "fontname", "DejaVu Sans");
  set(g, "labelloc", "t");
  set(g, "label", title);
  // Plan membership of the states comes from the plan rounds leaving them.
  std::set<Agnode_t*> prefix_nodes, cycle_nodes;
  for (Agnode_t* node = agfstnode(g); node != nullptr; node = agnxtnode(g, node)) {
    const std::string plan = get(node, "plan");
    if (has_flag(plan, "prefix")) prefix_nodes.insert(node);
    if (has_flag(plan, "cycle")) cycle_nodes.insert(node);
  }
  std::vector<Agedge_t*> idle_loops;
  for (Agnode_t* node = agfstnode(g); node != nullptr; node = agnxtnode(g, node)) {
    for (Agedge_t* edge = agfstout(g, node); edge != nullptr; edge = agnxtout(g, edge)) {
      const PlanRole role = plan_role(edge);
      if (role.prefix) prefix_nodes.insert(agtail(edge));
      if (role.cycle) cycle_nodes.insert(agtail(edge));
      const bool loop = aghead(edge) == agtail(edge);
      loop ? ++summary.self_loops : ++summary.transitions;
      set(edge, "color", "#888888");
      set(edge, "penwidth", "1");
      set(edge, "arrowsize", "0.7");
      set(edge, "fontname", "DejaVu Sans");
      set(edge, "fontsize", "10");
      if (role.prefix || role.cycle) {
        set(edge, "color", role.cycle ? kCycleColor : kPrefixColor);
        set(edge, "fontcolor", role.cycle ? kCycleColor : kPrefixColor);
        set(edge, "penwidth", "3");
      } else if (loop) {
        idle_loops.push_back(edge);
      }
    }
  }
  for (Agnode_t* node = agfstnode(g); node != nullptr; node = agnxtnode(g, node)) {
    ++summary.states;
    const std::string label = get(node, "label");
    set(node, "label", paper_notation(label.empty() || label == "\\N" ? std::string(agnameof(node)) : label));
    set(node, "shape", "box");
    set(node, "style", "rounded,filled");
    set(node, "fontname", "DejaVu Sans");
    set(node, "fillcolor", "white");
    set(node, "color", "#555555");
    set(node, "penwidth", "1");
    const bool in_prefix = prefix_nodes.count(node) > 0, in_cycle = cycle_nodes.count(node) > 0;
    summary.prefix_states += in_prefix;
    summary.cycle_states += in_cycle;
    if (in_prefix || in_cycle) {
      set(node, "color", in_cycle ? kCycleColor : kPrefixColor);
      set(node, "penwidth", "3");
    }
    if (get(node, "reachable") == "false") {
      ++summary.unreachable_states;
      set(node, "fillcolor", "#f4a6a6");
    }
    if (get(node, "initial") == "true" || std::string(agnameof(node)) == "s0") set(node, "fillcolor", "#9fdf9f");
    if (get(node, "left_out") == "true") {  // a count of states not drawn, not a state
      --summary.states;
      set(node, "style", "dashed");
      set(node, "fontcolor", "#555555");
    }
  }
  if (!plan_path.empty()) {
    const ltl::PlanDocument plan = ltl::read_plan_json(plan_path);
    auto agree = [&](const char* what, long long in_dot, long long in_plan) {
      require_input(in_dot == in_plan, dot_name + " and " + plan_path.string() + " disagree: the DOT has " +
                                           grouped(static_cast<std::uint64_t>(in_dot)) + " " + what + ", the plan " + grouped(static_cast<std::uint64_t>(in_plan)));
    };
    agree("reachable states", summary.states - summary.unreachable_states, static_cast<long long>(plan.plan.ts.reachable));
    agree("transitions between distinct states", summary.transitions, static_cast<long long>(plan.plan.ts.transitions));
    auto distinct = [](const std::vector<DiscreteState>& states) {
      std::set<std::vector<int>> keys;
      for (const DiscreteState& s : states) {
        std::vector<int> key = s.agent_region;
        key.insert(key.end(), s.object_region.begin(), s.object_region.end());
        key.insert(key.end(), s.grasp.begin(), s.grasp.end());
        keys.insert(key);
      }
      return static_cast<long long>(keys.size());
    };
    agree("prefix states", summary.prefix_states, distinct(plan.plan.prefix));
    agree("cycle states", summary.cycle_states, distinct(plan.plan.suffix));
    label_plan_edges(g, plan);
  }
  // Every state has its all-idle self-loop; drawing them would only clutter the figure.
  for (Agedge_t* loop : idle_loops) agdelete(g, loop);
  return {std::move(graph), summary};
}

// Whether two nodes' boxes overlap in the layout of `g` just made (positions in points, sizes in
// inches).
bool nodes_overlap(Agraph_t* g) {
  std::vector<std::array<double, 4>> boxes;  // centre x, centre y, half width, half height
  for (Agnode_t* node = agfstnode(g); node != nullptr; node = agnxtnode(g, node))
    boxes.push_back({ND_coord(node).x, ND_coord(node).y, ND_width(node) * 36, ND_height(node) * 36});
  for (std::size_t a = 0; a < boxes.size(); ++a)
    for (std::size_t b = a + 1; b < boxes.size(); ++b)
      if (std::abs(boxes[a][0] - boxes[b][0]) < boxes[a][2] + boxes[b][2] && std::abs(boxes[a][1] - boxes[b][1]) < boxes[a][3] + boxes[b][3])
        return true;
  return false;
}

// Styles and lays out a DOT graph of TS states under `title` (style_dot) and writes `output`.
TsGraphSummary render_dot(const std::string& text, const std::string& dot_name, const std::filesystem::path& plan_path,
                          const std::filesystem::path& output, const std::string& title, bool layered) {
  std::string format = output.extension().string();
  if (!format.empty()) format.erase(0, 1);
  std::transform(format.begin(), format.end(), format.begin(), ::tolower);
  require_input(format == "png" || format == "svg" || format == "pdf",
                output.string() + ": fig3 output must end in .png, .svg or .pdf");
  require_output_path(output);  // before the layout work
  const StyledGraph styled = style_dot(text, dot_name, plan_path, title);
  Agraph_t* g = styled.graph.get();
  const TsGraphSummary& summary = styled.summary;

  std::unique_ptr<GVC_t, int (*)(GVC_t*)> context(gvContext(), gvFreeContext);
  // A small TS is a few cycles of rounds: a circular layout shows them as rings, like the paper's
  // figure. Large ones are unreadable in a circle and get the layered layout, as does a neighbourhood
  // (the plan read from left to right, successors fanning out).
  const char* engine = !layered && summary.states <= 40 ? "circo" : "dot";
  require_input(gvLayout(context.get(), g, engine) == 0, dot_name + ": Graphviz layout failed");
  // circo places nodes on circles without regard to their widths along a chain of blocks, and may
  // stack two of them: such a graph is laid out in layers instead.
  if (std::string(engine) == "circo" && nodes_overlap(g)) {
    gvFreeLayout(context.get(), g);
    require_input(gvLayout(context.get(), g, "dot") == 0, dot_name + ": Graphviz layout failed");
  }
  char* data = nullptr;
  unsigned int length = 0;
  const int rendered = gvRenderData(context.get(), g, format.c_str(), &data, &length);
  const std::string encoded = rendered == 0 && data != nullptr ? std::string(data, length) : std::string();
  gvFreeRenderData(data);
  gvFreeLayout(context.get(), g);
  require_input(rendered == 0 && !encoded.empty(), output.string() + ": Graphviz could not render " + format);
  write_file_atomically(output, internal::with_ferry_signature(encoded, format));
  return summary;
}

// "(pi1, pi2, pi1, AG1,0, AG2,0)", as ltl::transition_system_dot labels its nodes.
std::string state_label(const ltl::PlanningProblem& problem, const DiscreteState& state) {
  std::vector<std::string> parts;
  for (int r : state.agent_region) parts.push_back(problem.regions[r]);
  for (int r : state.object_region) parts.push_back(problem.regions[r]);
  for (std::size_t i = 0; i < state.grasp.size(); ++i) parts.push_back("AG" + std::to_string(i + 1) + "," + std::to_string(state.grasp[i] + 1));
  std::string text = "(";
  for (std::size_t k = 0; k < parts.size(); ++k) text += (k ? ", " : "") + parts[k];
  return text + ")";
}

}  // namespace

bool drawable_whole(const ltl::TsCounts& ts) {
  return ts.reachable <= static_cast<std::uint64_t>(kMaxDrawnStates) && ts.transitions <= static_cast<std::uint64_t>(kMaxDrawnEdges);
}

TsGraphSummary render_transition_system_text(const std::string& text, const std::string& dot_name,
                                             const std::filesystem::path& plan_path, const std::filesystem::path& output) {
  return render_dot(text, dot_name, plan_path, output, kTransitionSystemTitle, false);
}

TsGraphSummary read_transition_system_text(const std::string& text, const std::string& dot_name,
                                           const std::filesystem::path& plan_path) {
  return style_dot(text, dot_name, plan_path, kTransitionSystemTitle).summary;
}

TsGraphSummary render_transition_system(const std::filesystem::path& dot_path, const std::filesystem::path& plan_path,
                                        const std::filesystem::path& output) {
  return render_transition_system_text(read_input_file(dot_path, "DOT graph", kMaxTextInputBytes), dot_path.string(), plan_path, output);
}

NeighbourhoodSummary render_plan_neighbourhood(const ltl::PlanningProblem& problem, const ltl::Plan& plan,
                                               const std::filesystem::path& output) {
  require_input(plan.status == ltl::PlanStatus::kSatisfied && !plan.suffix.empty(),
                output.string() + ": the plan's neighbourhood needs a satisfied plan (got status " + ltl::status_name(plan.status) + ")");
  ltl::TransitionSystem ts = ltl::transition_system_for(problem);
  DiscreteNames names{problem.regions, {}, {}, problem.region_capacity, {}};
  for (const ltl::AgentSpec& agent : problem.agents) names.agents.push_back(agent.name);
  for (const ltl::ObjectSpec& object : problem.objects) {
    names.objects.push_back(object.name);
    names.object_carriers.push_back(object.carriers);
  }
  ltl::TsCounts counts;
  try {
    counts = ts.counts();  // explores every state, so find() knows the plan's
  } catch (const ltl::BudgetExceeded& exceeded) {
    throw InputError(output.string() + ": the transition system is too large to explore (" + exceeded.what() + ")");
  }
  require_input(plan.ts.reachable == counts.reachable && plan.ts.transitions == counts.transitions,
                output.string() + ": the plan was made for a transition system of " + grouped(plan.ts.reachable) + " states and " +
                    grouped(plan.ts.transitions) + " transitions, this one has " + grouped(counts.reachable) + " and " +
                    grouped(counts.transitions));
  NeighbourhoodSummary summary;
  summary.reachable = counts.reachable;
  summary.transitions = counts.transitions;
  // The plan's run of state ids: prefix, one cycle, and back to the cycle's start.
  std::vector<int> run;
  const auto id_of = [&](const DiscreteState& state) {
    const std::optional<int> id = ts.find(state);
    require_input(id.has_value(), output.string() + ": the plan's state " + state_label(problem, state) + " is not a reachable state of the transition system");
    return *id;
  };
  for (const DiscreteState& state : plan.prefix) run.push_back(id_of(state));
  for (const DiscreteState& state : plan.suffix) run.push_back(id_of(state));
  run.push_back(run[plan.prefix.size()]);
  std::vector<int> plan_states;  // in order of first appearance
  std::map<int, bool> on_cycle;
  for (std::size_t r = 0; r + 1 < run.size(); ++r) {
    if (!on_cycle.count(run[r])) plan_states.push_back(run[r]);
    on_cycle[run[r]] = on_cycle[run[r]] || r >= plan.prefix.size();
  }
  summary.plan_states = static_cast<int>(plan_states.size());
  // Every plan state may need its "+N more" node and edge: those are reserved first.
  require_input(2 * summary.plan_states <= kMaxDrawnStates && plan.prefix.size() + plan.suffix.size() + summary.plan_states <= kMaxDrawnEdges,
                output.string() + ": the plan has " + grouped(static_cast<std::uint64_t>(summary.plan_states)) + " states and " +
                    grouped(plan.prefix.size() + plan.suffix.size()) + " rounds, too many to draw (at most " +
                    grouped(kMaxDrawnStates / 2) + " states)");
  std::ostringstream dot;
  const auto node = [&](int id, const std::string& attributes) {
    dot << "  s" << id << " [label=\"" << state_label(problem, ts.state(id)) << "\"" << attributes << "];\n";
  };
  dot << "digraph plan_neighbourhood {\n";
  for (const int id : plan_states)
    node(id, std::string(" plan=\"") + (on_cycle[id] ? "cycle" : "prefix") + "\"" + (id == ts.initial_state() ? " initial=\"true\"" : ""));
  std::set<std::pair<int, int>> plan_edges;
  for (std::size_t r = 0; r + 1 < run.size(); ++r) {
    const bool cycle = r >= plan.prefix.size();
    if (!plan_edges.insert({run[r], run[r + 1]}).second) continue;
    const std::string round_name = cycle ? "s" + std::to_string(r - plan.prefix.size()) : "p" + std::to_string(r);
    dot << "  s" << run[r] << " -> s" << run[r + 1] << " [plan=\"" << (cycle ? "cycle" : "prefix") << "\" label=\""
        << plan_edge_label(round_name, names, round_between(ts.state(run[r]), ts.state(run[r + 1]))) << "\"];\n";
  }
  std::set<int> drawn(plan_states.begin(), plan_states.end());
  const std::size_t max_nodes = static_cast<std::size_t>(kMaxDrawnStates - summary.plan_states);
  std::size_t edges_left = static_cast<std::size_t>(kMaxDrawnEdges) - plan_edges.size() - plan_states.size();
  for (const int id : plan_states) {
    int shown = 0;
    std::uint64_t left_out = 0;
    for (const std::uint32_t next : ts.successors(id)) {
      const int to = static_cast<int>(next);
      if (to == id || plan_edges.count({id, to})) continue;
      if (!drawn.count(to) && shown < kNeighbourhoodSuccessors && drawn.size() < max_nodes && edges_left > 0) {
        node(to, " fontsize=10");
        drawn.insert(to);
        ++shown;
        ++summary.successors_drawn;
      }
      if (drawn.count(to) && edges_left > 0) {
        dot << "  s" << id << " -> s" << to << ";\n";
        --edges_left;
      } else {
        ++left_out;
      }
    }
    summary.successors_left_out += left_out;
    if (left_out > 0) {
      dot << "  more" << id << " [label=\"+" << grouped(static_cast<std::uint64_t>(left_out)) << " more successor" << (left_out == 1 ? "" : "s") << "\" left_out=\"true\" fontsize=10];\n";
      dot << "  s" << id << " -> more" << id << " [style=dashed];\n";
    }
  }
  dot << "}\n";
  std::ostringstream title;
  title << "Plan neighbourhood of a transition system of " << grouped(summary.reachable) << " states and " << grouped(summary.transitions)
        << " transitions, too large to draw whole\\nplan states (blue prefix, orange cycle, green initial) and up to "
        << kNeighbourhoodSuccessors << " direct successors of each; " << grouped(summary.successors_left_out) << " further rounds from plan states not drawn";
  render_dot(dot.str(), "the plan's neighbourhood", "", output, title.str(), true);
  return summary;
}

}  // namespace ferry::viz
