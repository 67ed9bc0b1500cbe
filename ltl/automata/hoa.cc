#include "ltl/automata/hoa.h"

#include <map>
#include <memory>
#include <optional>
#include <set>

#include "common/echoed.h"
#include "common/errors.h"
#include "ltl/automata/guard_algebra.h"
#include "ltl/automata/internal/text_cursor.h"

namespace ferry::ltl {
namespace {

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string hoa_label(const Guard& guard, int num_propositions) {
  if (guard.cubes.empty()) return "f";
  std::string text;
  for (size_t c = 0; c < guard.cubes.size(); ++c) {
    const Cube& cube = guard.cubes[c];
    if (cube.positive == 0 && cube.negative == 0) return "t";
    if (c > 0) text += " | ";
    bool first = true;
    for (int p = 0; p < num_propositions; ++p) {
      const PropSet bit = PropSet{1} << p;
      if (!((cube.positive | cube.negative) & bit)) continue;
      if (!first) text += "&";
      if (cube.negative & bit) text += "!";
      text += std::to_string(p);
      first = false;
    }
  }
  return text;
}

std::string mark_text(std::uint32_t marks) {
  if (marks == 0) return "";
  std::string text = " {";
  bool first = true;
  for (int k = 0; k < 32; ++k) {
    if (!(marks >> k & 1U)) continue;
    if (!first) text += ' ';
    text += std::to_string(k);
    first = false;
  }
  return text + "}";
}

// ---- reading ---------------------------------------------------------------------------------

enum class Kind { kEnd, kHeader, kIdentifier, kString, kInteger, kAlias, kPunctuation };

struct HoaToken {
  Kind kind = Kind::kEnd;
  std::string text;  ///< header name without ':', identifier, string content, digits, "@name", char
  int line = 1;
  int column = 1;
};

class HoaLexer {
 public:
  HoaLexer(std::string_view text, const std::string& source) : cursor_(text), source_(source) {}

  [[noreturn]] void fail(int line, int column, const std::string& message) const {
    throw InputError(source_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                     message);
  }
  [[noreturn]] void fail(const HoaToken& at, const std::string& message) const {
    fail(at.line, at.column, message);
  }

  HoaToken next() {
    skip_space_and_comments();
    HoaToken token;
    token.line = cursor_.line();
    token.column = cursor_.column();
    if (cursor_.at_end()) return token;
    const char c = cursor_.peek();
    if (c == '"') {
      std::optional<std::string> content = cursor_.read_quoted();
      if (!content) fail(token, "unterminated string");
      token.text = std::move(*content);
      token.kind = Kind::kString;
      return token;
    }
    auto is_digit = [](char d) { return d >= '0' && d <= '9'; };
    if (is_digit(c)) {
      token.text = cursor_.take_while(is_digit);
      token.kind = Kind::kInteger;
      return token;
    }
    auto is_name_char = [&](char d) {
      return (d >= 'a' && d <= 'z') || (d >= 'A' && d <= 'Z') || is_digit(d) || d == '_' || d == '-' || d == '.';
    };
    if (c == '@' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_') {
      token.text += c;
      cursor_.advance();
      token.text += cursor_.take_while(is_name_char);
      if (c == '@') {
        token.kind = Kind::kAlias;
      } else if (cursor_.peek() == ':') {
        cursor_.advance();
        token.kind = Kind::kHeader;
      } else {
        token.kind = Kind::kIdentifier;
      }
      return token;
    }
    if (cursor_.starts_with("--BODY-") || cursor_.starts_with("--END-") || cursor_.starts_with("--ABORT-")) {
      token.text = cursor_.take_while([](char d) { return d != '\n' && d != ' ' && d != '\t' && d != '\r'; });
      token.kind = Kind::kPunctuation;
      return token;
    }
    if (std::string_view("[]{}()!&|").find(c) != std::string_view::npos) {
      token.text = std::string(1, c);
      cursor_.advance();
      token.kind = Kind::kPunctuation;
      return token;
    }
    fail(token, std::string("unexpected character '") + c + "'");
  }

 private:
  void skip_space_and_comments() {
    while (true) {
      cursor_.skip_whitespace();
      if (!cursor_.starts_with("/*")) return;
      // HOA comments nest.
      const int line = cursor_.line(), column = cursor_.column();
      int depth = 0;
      do {
        if (cursor_.at_end()) fail(line, column, "unterminated comment");
        if (cursor_.starts_with("/*")) {
          ++depth;
          cursor_.advance(2);
        } else if (cursor_.starts_with("*/")) {
          --depth;
          cursor_.advance(2);
        } else {
          cursor_.advance();
        }
      } while (depth > 0);
    }
  }

  internal::TextCursor cursor_;
  const std::string& source_;
};

// A label expression in HOA syntax, converted to DNF on the fly.
class HoaReader {
 public:
  HoaReader(std::string_view text, const std::string& source) : lexer_(text, source) {
    current_ = lexer_.next();
  }

  Automaton read() {
    const HoaToken first = current_;
    if (first.kind != Kind::kHeader || first.text != "HOA")
      lexer_.fail(first, "expected 'HOA: v1' at the start of the automaton");
    advance();
    if (current_.kind != Kind::kIdentifier || current_.text != "v1")
      lexer_.fail(current_, "unsupported HOA version '" + echoed(current_.text) + "' (expected v1)");
    advance();
    read_headers();
    read_body();
    return finish();
  }

 private:
  void advance() { current_ = lexer_.next(); }

  int read_integer(const std::string& what) {
    if (current_.kind != Kind::kInteger) lexer_.fail(current_, "expected " + what);
    if (current_.text.size() > 9) lexer_.fail(current_, what + " " + current_.text + " is too large");
    const int value = std::stoi(current_.text);
    advance();
    return value;
  }

  void expect(const std::string& punctuation) {
    if (current_.kind != Kind::kPunctuation || current_.text != punctuation)
      lexer_.fail(current_, "expected '" + punctuation + "'");
    advance();
  }
  bool at(const std::string& punctuation) const {
    return current_.kind == Kind::kPunctuation && current_.text == punctuation;
  }

  void read_headers() {
    bool seen_acceptance = false;
    std::set<std::string> seen_headers;
    while (!(current_.kind == Kind::kPunctuation && current_.text == "--BODY--")) {
      if (current_.kind == Kind::kEnd) lexer_.fail(current_, "missing --BODY--");
      if (current_.kind != Kind::kHeader) lexer_.fail(current_, "expected a header name ending in ':'");
      const HoaToken header = current_;
      advance();
      // HOA v1: these headers may appear at most once (a second AP: would add propositions).
      static const std::set<std::string> kOnce = {"HOA", "States", "AP", "Acceptance", "acc-name", "name", "tool"};
      if (kOnce.count(header.text) && !seen_headers.insert(header.text).second)
        lexer_.fail(header, "header '" + echoed(header.text) + ":' given twice");
      if (header.text == "States") {
        const HoaToken count = current_;
        declared_states_ = read_integer("a number of states");
        if (declared_states_ > kMaxHoaStates)
          lexer_.fail(count, "States: " + std::to_string(declared_states_) + " is more than the " +
                                 std::to_string(kMaxHoaStates) + " states supported");
      } else if (header.text == "Start") {
        starts_.push_back(read_integer("a start state"));
        if (at("&")) lexer_.fail(current_, "alternating automata (Start: with '&') are not supported");
      } else if (header.text == "AP") {
        const HoaToken count_token = current_;
        const int count = read_integer("the number of atomic propositions");
        if (count > kMaxPropositions)
          lexer_.fail(count_token, "automaton has " + std::to_string(count) +
                                       " atomic propositions; at most " +
                                       std::to_string(kMaxPropositions) + " are supported");
        for (int i = 0; i < count; ++i) {
          if (current_.kind != Kind::kString) lexer_.fail(current_, "expected a quoted proposition name");
          propositions_.push_back(current_.text);
          advance();
        }
      } else if (header.text == "Alias") {
        if (current_.kind != Kind::kAlias) lexer_.fail(current_, "expected an alias name '@…'");
        const std::string name = current_.text;
        advance();
        aliases_[name] = label(false);
      } else if (header.text == "Acceptance") {
        read_acceptance();
        seen_acceptance = true;
      } else if (header.text == "name") {
        if (current_.kind == Kind::kString) {
          name_ = current_.text;
          advance();
        }
      } else if (header.text[0] >= 'A' && header.text[0] <= 'Z' && header.text != "HOA") {
        // Uppercase headers carry semantics (HOA spec); an unknown one cannot be ignored safely.
        lexer_.fail(header, "unsupported header '" + echoed(header.text) + ":'");
      } else {
        // Informative headers (acc-name, tool, properties, …): skip their values, noting
        // "state-acc", which makes a Büchi automaton without accepting states state-based.
        while (current_.kind != Kind::kHeader && current_.kind != Kind::kEnd &&
               !(current_.kind == Kind::kPunctuation && current_.text == "--BODY--")) {
          if (header.text == "properties" && current_.kind == Kind::kIdentifier &&
              current_.text == "state-acc")
            declared_state_acceptance_ = true;
          advance();
        }
      }
    }
    if (!seen_acceptance) lexer_.fail(current_, "missing 'Acceptance:' header");
    if (starts_.empty()) lexer_.fail(current_, "missing 'Start:' header");
    advance();  // --BODY--
  }

  void read_acceptance() {
    num_sets_ = read_integer("the number of acceptance sets");
    if (num_sets_ > 32) lexer_.fail(current_, "more than 32 acceptance sets are not supported");
    std::set<int> required;
    if (current_.kind == Kind::kIdentifier && current_.text == "t") {
      advance();
    } else {
      while (true) {
        const HoaToken term = current_;
        if (term.kind != Kind::kIdentifier || term.text != "Inf")
          lexer_.fail(term, "only Büchi and generalized Büchi acceptance (t or Inf(0)&Inf(1)&…) "
                            "is supported, found '" + echoed(term.text) + "'");
        advance();
        expect("(");
        if (at("!")) lexer_.fail(current_, "Inf(!k) is not supported");
        const HoaToken set = current_;
        const int k = read_integer("an acceptance set number");
        if (k >= num_sets_) lexer_.fail(set, "acceptance set " + std::to_string(k) + " is not declared");
        required.insert(k);
        expect(")");
        if (!at("&")) break;
        advance();
      }
      if (at("|")) lexer_.fail(current_, "disjunctive acceptance conditions are not supported");
    }
    // Sets that the condition does not mention are irrelevant; renumber the others 0..m-1.
    for (int k : required) set_index_[k] = static_cast<int>(set_index_.size());
  }

  std::uint32_t read_marks() {
    std::uint32_t marks = 0;
    if (!at("{")) return marks;
    advance();
    while (!at("}")) {
      const HoaToken set = current_;
      const int k = read_integer("an acceptance set number or '}'");
      if (k >= num_sets_) lexer_.fail(set, "acceptance set " + std::to_string(k) + " is not declared");
      auto found = set_index_.find(k);
      if (found != set_index_.end()) marks |= std::uint32_t{1} << found->second;
    }
    advance();
    return marks;
  }

  // label := conjunction ('|' conjunction)*;  returns the DNF (negated: of its complement).
  Guard label(bool negated) {
    Guard result = label_conjunction(negated);
    while (at("|")) {
      advance();
      Guard more = label_conjunction(negated);
      result = negated ? conjoin(result, more) : disjoin(result, more);
    }
    return result;
  }
  Guard label_conjunction(bool negated) {
    Guard result = label_atom(negated);
    while (at("&")) {
      advance();
      Guard more = label_atom(negated);
      result = negated ? disjoin(result, more) : conjoin(result, more);
    }
    return result;
  }
  Guard label_atom(bool negated) {
    if (++label_depth_ > 1000) lexer_.fail(current_, "label nested too deeply");
    Guard result;
    const HoaToken token = current_;
    if (at("!")) {
      advance();
      result = label_atom(!negated);
    } else if (at("(")) {
      advance();
      result = label(negated);
      expect(")");
    } else if (token.kind == Kind::kIdentifier && (token.text == "t" || token.text == "f")) {
      advance();
      result = (token.text == "t") != negated ? Guard::always() : Guard::never();
    } else if (token.kind == Kind::kInteger) {
      const int p = read_integer("a proposition number");
      if (p >= static_cast<int>(propositions_.size()))
        lexer_.fail(token, "proposition " + std::to_string(p) + " is not declared in 'AP:'");
      const PropSet bit = PropSet{1} << p;
      result.cubes.push_back(negated ? Cube{0, bit} : Cube{bit, 0});
    } else if (token.kind == Kind::kAlias) {
      auto found = aliases_.find(token.text);
      if (found == aliases_.end()) lexer_.fail(token, "undefined alias '" + echoed(token.text) + "'");
      advance();
      result = negated ? negate(found->second) : found->second;
    } else {
      lexer_.fail(token, "expected a label expression");
    }
    --label_depth_;
    return result;
  }
  int state_number(const HoaToken& token, int value) {
    // Without a States: header the largest number sizes the automaton: bound it before allocating.
    if (value >= kMaxHoaStates)
      lexer_.fail(token, "state " + std::to_string(value) + " is beyond the " + std::to_string(kMaxHoaStates) +
                             " states supported");
    if (declared_states_ >= 0 && value >= declared_states_)
      lexer_.fail(token, "state " + std::to_string(value) + " is out of range (States: " +
                             std::to_string(declared_states_) + ")");
    if (value >= static_cast<int>(edges_.size())) {
      edges_.resize(static_cast<size_t>(value) + 1);
      state_marks_.resize(static_cast<size_t>(value) + 1, 0);
      defined_.resize(static_cast<size_t>(value) + 1, false);
    }
    return value;
  }

  void read_body() {
    while (true) {
      if (current_.kind == Kind::kPunctuation && current_.text == "--END--") {
        advance();
        break;
      }
      if (current_.kind == Kind::kPunctuation && current_.text == "--ABORT--")
        lexer_.fail(current_, "the producer aborted this automaton (--ABORT--)");
      if (current_.kind != Kind::kHeader || current_.text != "State")
        lexer_.fail(current_, "expected 'State:' or '--END--'");
      advance();
      std::optional<Guard> state_label;
      if (at("[")) {
        advance();
        state_label = label(false);
        expect("]");
      }
      const HoaToken id_token = current_;
      const int state = state_number(id_token, read_integer("a state number"));
      if (defined_[state])
        lexer_.fail(id_token, "state " + std::to_string(state) + " is defined twice");
      defined_[state] = true;
      if (current_.kind == Kind::kString) advance();  // state name
      const std::uint32_t marks = read_marks();
      state_marks_[state] = marks;
      if (marks != 0) any_state_marks_ = true;
      while (!(current_.kind == Kind::kHeader && current_.text == "State") &&
             !(current_.kind == Kind::kPunctuation &&
               (current_.text == "--END--" || current_.text == "--ABORT--"))) {
        if (current_.kind == Kind::kEnd) lexer_.fail(current_, "missing --END--");
        Guard guard;
        if (at("[")) {
          if (state_label) lexer_.fail(current_, "an edge label in a state that has a label");
          advance();
          guard = label(false);
          expect("]");
        } else if (state_label) {
          guard = *state_label;
        } else {
          lexer_.fail(current_, "implicit labels (edges without [label]) are not supported");
        }
        const HoaToken target_token = current_;
        const int target = state_number(target_token, read_integer("a target state"));
        if (at("&")) lexer_.fail(current_, "alternating automata (targets joined by '&') are not supported");
        const std::uint32_t edge_marks = read_marks();
        if (edge_marks != 0) any_edge_marks_ = true;
        Guard simplified = simplify_guard(std::move(guard));
        // An edge labelled false (e.g. [0 & !0]) can never be taken: drop it, as the writer does.
        if (!simplified.cubes.empty()) edges_[state].push_back(Transition{target, std::move(simplified), edge_marks});
      }
    }
    if (current_.kind != Kind::kEnd) lexer_.fail(current_, "unexpected text after --END--");
  }

  Automaton finish() {
    for (int s : starts_) state_number(HoaToken{}, s);
    if (declared_states_ > static_cast<int>(edges_.size())) {
      edges_.resize(static_cast<size_t>(declared_states_));
      state_marks_.resize(static_cast<size_t>(declared_states_), 0);
    }
    Automaton a;
    a.propositions = propositions_;
    a.name = name_;
    const int num_sets = static_cast<int>(set_index_.size());
    a.state_based_acceptance =
        num_sets == 1 && !any_edge_marks_ && (any_state_marks_ || declared_state_acceptance_);
    a.num_acceptance_sets = a.state_based_acceptance ? 1 : num_sets;
    a.out = edges_;
    if (a.state_based_acceptance) {
      for (std::uint32_t marks : state_marks_) a.accepting.push_back(marks != 0);
    } else {
      // A state mark means every edge leaving the state carries it.
      for (size_t s = 0; s < a.out.size(); ++s)
        for (Transition& e : a.out[s]) e.marks |= state_marks_[s];
    }
    if (starts_.size() == 1) {
      a.initial_state = starts_[0];
      return a;
    }
    // Several initial states: a fresh one with the union of their edges (it is never re-entered,
    // so its own acceptance does not matter).
    std::vector<Transition> fresh;
    for (int s : starts_) fresh.insert(fresh.end(), a.out[s].begin(), a.out[s].end());
    a.initial_state = a.num_states();
    a.out.push_back(std::move(fresh));
    if (a.state_based_acceptance) a.accepting.push_back(false);
    return a;
  }

  HoaLexer lexer_;
  HoaToken current_;
  int declared_states_ = -1;
  std::vector<int> starts_;
  std::vector<std::string> propositions_;
  std::map<std::string, Guard> aliases_;
  int num_sets_ = 0;
  std::map<int, int> set_index_;
  std::string name_;
  std::vector<std::vector<Transition>> edges_;
  std::vector<std::uint32_t> state_marks_;
  std::vector<bool> defined_;  ///< per state number: its State: line has been read
  bool any_state_marks_ = false;
  bool any_edge_marks_ = false;
  bool declared_state_acceptance_ = false;
  int label_depth_ = 0;
};

}  // namespace

std::string write_hoa(const Automaton& a) {
  const int num_props = static_cast<int>(a.propositions.size());
  FERRY_CHECK(num_props <= kMaxPropositions);
  std::string out = "HOA: v1\n";
  if (!a.name.empty()) out += "name: " + quoted(a.name) + "\n";
  out += "States: " + std::to_string(a.num_states()) + "\n";
  out += "Start: " + std::to_string(a.initial_state) + "\n";
  out += "AP: " + std::to_string(num_props);
  for (const std::string& p : a.propositions) out += " " + quoted(p);
  out += "\n";
  const int n = a.state_based_acceptance ? 1 : a.num_acceptance_sets;
  if (n == 0) {
    out += "acc-name: all\nAcceptance: 0 t\n";
  } else if (a.state_based_acceptance || n == 1) {
    out += "acc-name: Buchi\nAcceptance: 1 Inf(0)\n";
  } else {
    out += "acc-name: generalized-Buchi " + std::to_string(n) + "\nAcceptance: " +
           std::to_string(n) + " ";
    for (int k = 0; k < n; ++k) out += (k > 0 ? "&Inf(" : "Inf(") + std::to_string(k) + ")";
    out += "\n";
  }
  out += "properties: trans-labels explicit-labels ";
  out += a.state_based_acceptance ? "state-acc\n" : "trans-acc\n";
  out += "--BODY--\n";
  for (int s = 0; s < a.num_states(); ++s) {
    out += "State: " + std::to_string(s);
    if (a.state_based_acceptance && a.accepting[s]) out += " {0}";
    out += "\n";
    for (const Transition& e : a.out[s]) {
      if (e.guard.cubes.empty()) continue;
      out += "[" + hoa_label(e.guard, num_props) + "] " + std::to_string(e.target);
      if (!a.state_based_acceptance) out += mark_text(e.marks);
      out += "\n";
    }
  }
  out += "--END--\n";
  return out;
}

Automaton read_hoa(std::string_view text, const std::string& source_name) {
  return HoaReader(text, source_name).read();
}

}  // namespace ferry::ltl
