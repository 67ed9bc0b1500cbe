#include "external_translators.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace ferry::ltl::testing {
namespace {

// Thrown when a reference tool exceeds its time budget (coreutils `timeout` exits with 124).
struct ToolTimeout : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string run(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run " + command);
  std::string output;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = pclose(pipe);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 124) throw ToolTimeout(command);
  if (status != 0) throw std::runtime_error("'" + command + "' failed with status " + std::to_string(status) + ":\n" + output);
  return output;
}

// ---- a tiny DNF for parsed guards (independent of ltl/guard_algebra) ----
using Dnf = std::vector<Cube>;
Dnf dnf_and(const Dnf& a, const Dnf& b) {
  Dnf r;
  for (const Cube& x : a)
    for (const Cube& y : b) {
      Cube c{x.positive | y.positive, x.negative | y.negative};
      if ((c.positive & c.negative) == 0) r.push_back(c);
    }
  return r;
}
Dnf dnf_or(Dnf a, const Dnf& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
Dnf dnf_constant(bool value) { return value ? Dnf{Cube{}} : Dnf{}; }
Dnf dnf_literal(int index, bool negated) {
  const PropSet bit = PropSet{1} << index;
  return {negated ? Cube{0, bit} : Cube{bit, 0}};
}

int proposition_index(const std::vector<std::string>& propositions, const std::string& name) {
  for (size_t i = 0; i < propositions.size(); ++i)
    if (propositions[i] == name) return static_cast<int>(i);
  throw std::runtime_error("unknown proposition '" + name + "' in external automaton");
}

// Spin guard expressions: ( ) ! && || 1 0 true false identifiers.
class SpinGuardParser {
 public:
  SpinGuardParser(const std::string& text, const std::vector<std::string>& propositions)
      : text_(text), propositions_(propositions) {}
  Dnf parse() {
    Dnf d = disjunction(false);
    skip();
    if (pos_ != text_.size()) throw std::runtime_error("bad spin guard: " + text_);
    return d;
  }

 private:
  void skip() {
    while (pos_ < text_.size() && isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool eat(const std::string& s) {
    skip();
    if (text_.compare(pos_, s.size(), s) == 0) {
      pos_ += s.size();
      return true;
    }
    return false;
  }
  Dnf disjunction(bool neg) {
    Dnf d = conjunction(neg);
    while (eat("||")) d = neg ? dnf_and(d, conjunction(neg)) : dnf_or(d, conjunction(neg));
    return d;
  }
  Dnf conjunction(bool neg) {
    Dnf d = unary(neg);
    while (eat("&&")) d = neg ? dnf_or(d, unary(neg)) : dnf_and(d, unary(neg));
    return d;
  }
  Dnf unary(bool neg) {
    if (eat("!")) return unary(!neg);
    if (eat("(")) {
      Dnf d = disjunction(neg);
      if (!eat(")")) throw std::runtime_error("missing ) in spin guard: " + text_);
      return d;
    }
    skip();
    size_t end = pos_;
    while (end < text_.size() && (isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '_')) ++end;
    const std::string word = text_.substr(pos_, end - pos_);
    pos_ = end;
    if (word == "1" || word == "true") return dnf_constant(!neg);
    if (word == "0" || word == "false") return dnf_constant(neg);
    if (word.empty()) throw std::runtime_error("bad spin guard: " + text_);
    return dnf_literal(proposition_index(propositions_, word), neg);
  }
  const std::string& text_;
  const std::vector<std::string>& propositions_;
  size_t pos_ = 0;
};

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string strip_comments(std::string text) {
  size_t start;
  while ((start = text.find("/*")) != std::string::npos) {
    const size_t end = text.find("*/", start);
    if (end == std::string::npos) throw std::runtime_error("unterminated comment in never claim");
    text.erase(start, end + 2 - start);
  }
  return text;
}

bool spin_printable(const FormulaPtr& f, std::string& out) {
  const auto& c = f->children();
  auto bin = [&](const std::string& op) {
    std::string a, b;
    if (!spin_printable(c[0], a) || !spin_printable(c[1], b)) return false;
    out = "(" + a + " " + op + " " + b + ")";
    return true;
  };
  std::string a, b;
  switch (f->op()) {
    case Op::kTrue: out = "true"; return true;
    case Op::kFalse: out = "false"; return true;
    case Op::kAtom: out = f->name(); return true;
    case Op::kNext: return false;
    case Op::kNot:
      if (!spin_printable(c[0], a)) return false;
      out = "!(" + a + ")";
      return true;
    case Op::kFinally:
      if (!spin_printable(c[0], a)) return false;
      out = "<>(" + a + ")";
      return true;
    case Op::kGlobally:
      if (!spin_printable(c[0], a)) return false;
      out = "[](" + a + ")";
      return true;
    case Op::kAnd:
    case Op::kOr: {
      std::string joined;
      for (const FormulaPtr& child : c) {
        if (!spin_printable(child, a)) return false;
        joined += (joined.empty() ? "" : (f->op() == Op::kAnd ? " && " : " || ")) + a;
      }
      out = "(" + joined + ")";
      return true;
    }
    case Op::kImplies: return bin("->");
    case Op::kEquiv: return bin("<->");
    case Op::kUntil: return bin("U");
    case Op::kRelease: return bin("V");
    case Op::kXor:
      if (!spin_printable(c[0], a) || !spin_printable(c[1], b)) return false;
      out = "((" + a + " && !" + b + ") || (!" + a + " && " + b + "))";
      return true;
    case Op::kWeakUntil:  // a W b = (a U b) || [] a
      if (!spin_printable(c[0], a) || !spin_printable(c[1], b)) return false;
      out = "((" + a + " U " + b + ") || [](" + a + "))";
      return true;
    case Op::kStrongRelease:  // a M b = b U (a && b)
      if (!spin_printable(c[0], a) || !spin_printable(c[1], b)) return false;
      out = "(" + b + " U (" + a + " && " + b + "))";
      return true;
  }
  return false;
}

std::string lbt_syntax(const FormulaPtr& f, const std::vector<std::string>& propositions) {
  const auto& c = f->children();
  auto sub = [&](size_t i) { return lbt_syntax(c[i], propositions); };
  switch (f->op()) {
    case Op::kTrue: return "t";
    case Op::kFalse: return "f";
    case Op::kAtom: return "p" + std::to_string(proposition_index(propositions, f->name()));
    case Op::kNot: return "! " + sub(0);
    case Op::kNext: return "X " + sub(0);
    case Op::kFinally: return "F " + sub(0);
    case Op::kGlobally: return "G " + sub(0);
    case Op::kAnd:
    case Op::kOr: {
      std::string text = sub(c.size() - 1);
      for (size_t i = c.size() - 1; i-- > 0;) text = std::string(f->op() == Op::kAnd ? "& " : "| ") + sub(i) + " " + text;
      return text;
    }
    case Op::kImplies: return "i " + sub(0) + " " + sub(1);
    case Op::kEquiv: return "e " + sub(0) + " " + sub(1);
    case Op::kXor: return "^ " + sub(0) + " " + sub(1);
    case Op::kUntil: return "U " + sub(0) + " " + sub(1);
    case Op::kRelease: return "V " + sub(0) + " " + sub(1);
    case Op::kWeakUntil: return "| U " + sub(0) + " " + sub(1) + " G " + sub(0);
    case Op::kStrongRelease: return "U " + sub(1) + " & " + sub(0) + " " + sub(1);
  }
  return "";
}

Dnf lbt_guard(std::istream& in, const std::vector<std::string>& propositions) {
  std::string token;
  if (!(in >> token)) throw std::runtime_error("truncated LBTT guard");
  if (token == "t") return dnf_constant(true);
  if (token == "f") return dnf_constant(false);
  if (token == "!") {
    // Negate by De Morgan on the DNF of the operand: complement of an OR of cubes.
    const Dnf inner = lbt_guard(in, propositions);
    Dnf result = dnf_constant(true);
    for (const Cube& cube : inner) {
      Dnf not_cube;
      for (int p = 0; p < 64; ++p) {
        const PropSet bit = PropSet{1} << p;
        if (cube.positive & bit) not_cube.push_back(Cube{0, bit});
        if (cube.negative & bit) not_cube.push_back(Cube{bit, 0});
      }
      result = dnf_and(result, not_cube);
    }
    return result;
  }
  if (token == "&" || token == "|") {
    const Dnf a = lbt_guard(in, propositions);
    const Dnf b = lbt_guard(in, propositions);
    return token == "&" ? dnf_and(a, b) : dnf_or(a, b);
  }
  if (token.size() > 1 && token[0] == 'p') {
    const int index = std::stoi(token.substr(1));
    if (index < 0 || index >= static_cast<int>(propositions.size())) throw std::runtime_error("bad LBTT proposition " + token);
    return dnf_literal(index, false);
  }
  throw std::runtime_error("bad LBTT guard token '" + token + "'");
}

// A fresh initial state with the union of the edges of several initial states.
void join_initial_states(Automaton& a, const std::vector<int>& initial) {
  if (initial.size() == 1) {
    a.initial_state = initial[0];
    return;
  }
  std::vector<Transition> edges;
  for (int s : initial) edges.insert(edges.end(), a.out[s].begin(), a.out[s].end());
  a.initial_state = a.num_states();
  a.out.push_back(edges);
  if (a.state_based_acceptance) a.accepting.push_back(false);
}

}  // namespace

bool program_available(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  return false;
}

std::optional<std::string> to_spin_syntax(const FormulaPtr& f) {
  std::string out;
  if (!spin_printable(f, out)) return std::nullopt;
  return out;
}

Automaton parse_never_claim(const std::string& text, const std::vector<std::string>& propositions) {
  Automaton a;
  a.propositions = propositions;
  a.state_based_acceptance = true;
  a.num_acceptance_sets = 1;
  std::map<std::string, int> state_of_label;
  std::vector<std::pair<int, std::string>> pending_gotos;  // (edge owner, label)
  struct PendingEdge {
    int source;
    Dnf guard;
    std::string target;  // "" = the universal sink
  };
  std::vector<PendingEdge> edges;
  std::vector<bool> accepting;
  std::vector<bool> universal;  // the state ends the claim (skip): it accepts everything
  int current = -1;
  bool in_labels = false;
  std::istringstream lines(strip_comments(text));
  std::string line;
  bool started = false;
  while (std::getline(lines, line)) {
    line = trim(line);
    if (line.empty()) continue;
    if (!started) {
      if (line.rfind("never", 0) == 0) started = true;
      continue;
    }
    if (line == "}") break;
    if (line.back() == ':' && line.find(' ') == std::string::npos) {
      const std::string label = line.substr(0, line.size() - 1);
      if (!in_labels) {
        current = static_cast<int>(accepting.size());
        accepting.push_back(false);
        universal.push_back(false);
        in_labels = true;
      }
      state_of_label[label] = current;
      if (label.rfind("accept", 0) == 0) accepting[current] = true;
      continue;
    }
    in_labels = false;
    if (current < 0) throw std::runtime_error("never claim statement before any label: " + line);
    if (line == "do" || line == "od;" || line == "if" || line == "fi;" || line == "od" || line == "fi") continue;
    if (line == "skip" || line == "skip;") {
      universal[current] = true;
      continue;
    }
    if (line == "false;" || line == "false") continue;
    if (line.rfind("::", 0) != 0) throw std::runtime_error("unexpected never claim line: " + line);
    std::string body = trim(line.substr(2));
    if (body == "false" || body == "(0)" || body == "(false)") continue;  // a branch never taken
    if (body.rfind("atomic", 0) == 0) {
      // atomic { (g) -> assert(!(g)) }: the claim is matched as soon as g holds.
      const size_t open = body.find('{'), arrow = body.find("->");
      edges.push_back({current, SpinGuardParser(trim(body.substr(open + 1, arrow - open - 1)), propositions).parse(), ""});
      continue;
    }
    const size_t arrow = body.find("-> goto");
    if (arrow == std::string::npos) throw std::runtime_error("unexpected never claim transition: " + line);
    const std::string guard = trim(body.substr(0, arrow));
    const std::string target = trim(body.substr(arrow + 7));
    edges.push_back({current, SpinGuardParser(guard, propositions).parse(), target});
  }
  const int sink = static_cast<int>(accepting.size());
  a.out.assign(static_cast<size_t>(sink) + 1, {});
  accepting.push_back(true);
  a.accepting = accepting;
  a.out[sink].push_back(Transition{sink, Guard{{Cube{}}}, 0});
  for (int s = 0; s < sink; ++s)
    if (universal[s]) a.out[s].push_back(Transition{sink, Guard{{Cube{}}}, 0});
  for (const PendingEdge& e : edges) {
    int target = sink;
    if (!e.target.empty()) {
      auto found = state_of_label.find(e.target);
      if (found == state_of_label.end()) throw std::runtime_error("goto to unknown label " + e.target);
      target = found->second;
    }
    if (!e.guard.empty()) a.out[e.source].push_back(Transition{target, Guard{e.guard}, 0});
  }
  a.initial_state = 0;
  return a;
}

std::optional<Automaton> translate_with_spin(const FormulaPtr& f, int timeout_seconds) {
  const std::optional<std::string> text = to_spin_syntax(f);
  if (!text) throw std::invalid_argument("spin -f cannot translate X: " + f->to_string());
  try {
    return parse_never_claim(
        run("timeout " + std::to_string(timeout_seconds) + " spin -f '" + *text + "' 2>&1"),
        atomic_propositions(f));
  } catch (const ToolTimeout&) {
    return std::nullopt;
  }
}

int spin_state_count(const FormulaPtr& f) {
  const std::optional<Automaton> claim = translate_with_spin(f, 60);
  if (!claim) throw std::runtime_error("spin -f took more than 60 s on " + f->to_string());
  const Automaton& a = *claim;
  // Spin's "accept_all: skip" state, its atomic asserts and the parser's sink all mean "accept
  // everything from here": they count as one state, and only if reachable.
  const int sink = a.num_states() - 1;
  auto accepts_everything = [&](int s) {
    return s == sink || (a.accepting[s] && a.out[s].size() == 1 && a.out[s][0].target == sink &&
                         a.out[s][0].guard.cubes.size() == 1 &&
                         a.out[s][0].guard.cubes[0].positive == 0 &&
                         a.out[s][0].guard.cubes[0].negative == 0);
  };
  std::vector<bool> seen(static_cast<size_t>(a.num_states()), false);
  std::vector<int> stack = {a.initial_state};
  seen[a.initial_state] = true;
  int count = 0;
  bool universal_reached = false;
  while (!stack.empty()) {
    const int s = stack.back();
    stack.pop_back();
    if (accepts_everything(s)) {
      universal_reached = true;
      continue;
    }
    ++count;
    for (const Transition& e : a.out[s])
      if (!seen[e.target]) {
        seen[e.target] = true;
        stack.push_back(e.target);
      }
  }
  return count + (universal_reached ? 1 : 0);
}

Automaton translate_with_lbt(const FormulaPtr& f) {
  const std::vector<std::string> propositions = atomic_propositions(f);
  char path[] = "/tmp/ferry_lbt_XXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0) throw std::runtime_error("mkstemp failed");
  close(fd);
  {
    std::ofstream input(path);
    input << lbt_syntax(f, propositions) << "\n";
  }
  std::string output;
  try {
    output = run(std::string("lbt < ") + path);
  } catch (...) {
    std::remove(path);
    throw;
  }
  std::remove(path);
  std::istringstream in(output);
  int num_states = 0, num_sets = 0;
  if (!(in >> num_states >> num_sets)) throw std::runtime_error("bad LBTT header: " + output);
  Automaton a;
  a.propositions = propositions;
  if (num_states == 0) {  // lbt's empty automaton: the formula is unsatisfiable
    a.out.resize(1);
    return a;
  }
  a.num_acceptance_sets = num_sets;
  a.state_based_acceptance = false;
  a.out.resize(num_states);
  std::map<int, int> index;
  auto state = [&](int id) {
    auto [it, fresh] = index.emplace(id, static_cast<int>(index.size()));
    if (static_cast<int>(index.size()) > num_states) throw std::runtime_error("too many LBTT states");
    (void)fresh;
    return it->second;
  };
  std::vector<int> initial;
  struct Raw {
    int source;
    int target_id;
    Dnf guard;
  };
  std::vector<Raw> raw;
  std::vector<std::uint32_t> state_marks(num_states, 0);
  for (int i = 0; i < num_states; ++i) {
    int id, is_initial;
    in >> id >> is_initial;
    const int s = state(id);
    if (is_initial) initial.push_back(s);
    int set;
    while (in >> set && set != -1) state_marks[s] |= std::uint32_t{1} << set;
    int target;
    while (in >> target && target != -1) raw.push_back({s, target, lbt_guard(in, propositions)});
  }
  if (!in) throw std::runtime_error("truncated LBTT output:\n" + output);
  // State acceptance of generalized sets becomes marks on the edges leaving the state.
  for (const Raw& r : raw)
    if (!r.guard.empty()) a.out[r.source].push_back(Transition{state(r.target_id), Guard{r.guard}, state_marks[r.source]});
  if (initial.empty()) throw std::runtime_error("LBTT automaton without initial state");
  join_initial_states(a, initial);
  return a;
}

}  // namespace ferry::ltl::testing
