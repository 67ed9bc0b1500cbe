#include "viz/ts_graph.h"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/read_file.h"
#include "common/errors.h"
#include "ltl/plan_io.h"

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

bool has_flag(const std::string& value, const std::string& word) {
  return std::regex_search(value, std::regex("(^|[ ,;])" + word + "($|[ ,;])"));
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
  if (std::regex_match(label, std::regex(R"([ps]\d+(,[ps]\d+)*)"))) {
    role.prefix = role.prefix || std::regex_search(label, std::regex(R"((^|,)p\d)"));
    role.cycle = role.cycle || std::regex_search(label, std::regex(R"((^|,)s\d)"));
  }
  return role;
}

// "(pi1, pi2, pi1, AG1,0, AG2,0)" → "(π1, π2, π1, AG₁,₀, AG₂,₀)": the paper's notation, when the
// label uses the plain spelling. Other labels pass unchanged.
std::string paper_notation(std::string label) {
  label = std::regex_replace(label, std::regex(R"(\bpi(\d+))"), "\xCF\x80$1");
  static const char* subscripts[] = {"\xE2\x82\x80", "\xE2\x82\x81", "\xE2\x82\x82", "\xE2\x82\x83", "\xE2\x82\x84",
                                     "\xE2\x82\x85", "\xE2\x82\x86", "\xE2\x82\x87", "\xE2\x82\x88", "\xE2\x82\x89"};
  std::smatch match;
  std::string out;
  const std::regex grasp(R"(\bAG_?(\d+),(\d+))");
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

const char* kPrefixColor = "#1f5fbf";
const char* kCycleColor = "#e07b00";

}  // namespace

TsGraphSummary render_transition_system(const std::filesystem::path& dot_path, const std::filesystem::path& plan_path,
                                        const std::filesystem::path& output) {
  return render_transition_system_text(read_input_file(dot_path, "DOT graph", kMaxTextInputBytes), dot_path.string(), plan_path, output);
}

TsGraphSummary render_transition_system_text(const std::string& text, const std::string& dot_name,
                                             const std::filesystem::path& plan_path, const std::filesystem::path& output) {
  std::string format = output.extension().string();
  if (!format.empty()) format.erase(0, 1);
  std::transform(format.begin(), format.end(), format.begin(), ::tolower);
  require_input(format == "png" || format == "svg" || format == "pdf",
                output.string() + ": fig3 output must end in .png, .svg or .pdf");

  std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> graph(parse_dot(text, dot_name), agclose);
  Agraph_t* g = graph.get();
  // Graphviz's layout is superlinear and recursive: bound the graph before it runs.
  require_input(agnnodes(g) <= kMaxDrawnStates && agnedges(g) <= kMaxDrawnEdges,
                dot_name + ": " + std::to_string(agnnodes(g)) + " states and " + std::to_string(agnedges(g)) +
                    " edges are too many to draw (at most " + std::to_string(kMaxDrawnStates) + " states and " +
                    std::to_string(kMaxDrawnEdges) + " edges)");

  TsGraphSummary summary;
  set(g, "rankdir", "LR");
  set(g, "nodesep", "0.35");
  set(g, "ranksep", "0.6");
  set(g, "fontname", "DejaVu Sans");
  set(g, "labelloc", "t");
  set(g, "label",
      "Transition system: green = initial state, red = unreachable, blue = plan prefix, orange = plan cycle");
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
  }
  if (!plan_path.empty()) {
    const ltl::PlanDocument plan = ltl::read_plan_json(plan_path);
    auto agree = [&](const char* what, long long in_dot, long long in_plan) {
      require_input(in_dot == in_plan, dot_name + " and " + plan_path.string() + " disagree: the DOT has " +
                                           std::to_string(in_dot) + " " + what + ", the plan " + std::to_string(in_plan));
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
  }
  // Every state has its all-idle self-loop; drawing them would only clutter the figure.
  for (Agedge_t* loop : idle_loops) agdelete(g, loop);

  std::unique_ptr<GVC_t, int (*)(GVC_t*)> context(gvContext(), gvFreeContext);
  // A small TS is a few cycles of rounds: a circular layout shows them as rings, like the paper's
  // figure. Large ones are unreadable in a circle and get the layered layout.
  const char* engine = summary.states <= 40 ? "circo" : "dot";
  require_input(gvLayout(context.get(), g, engine) == 0, dot_name + ": Graphviz layout failed");
  AtomicOutputPath file(output);
  const int rendered = gvRenderFilename(context.get(), g, format.c_str(), file.temporary().string().c_str());
  gvFreeLayout(context.get(), g);
  require_input(rendered == 0, output.string() + ": Graphviz could not render " + format);
  file.commit();
  return summary;
}

}  // namespace ferry::viz
