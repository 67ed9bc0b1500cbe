#include "ltl/automata/formula.h"

#include <algorithm>
#include <set>

#include "common/errors.h"

namespace ferry::ltl {
namespace {

// FNV-1a style mixing: deterministic across platforms and runs (std::hash<std::string> is not
// guaranteed to be), so that sorted conjunctions print the same everywhere.
std::size_t mix(std::size_t seed, std::size_t value) {
  constexpr std::uint64_t kPrime = 1099511628211ULL;
  std::uint64_t h = static_cast<std::uint64_t>(seed);
  for (int byte = 0; byte < 8; ++byte) {
    h ^= (static_cast<std::uint64_t>(value) >> (8 * byte)) & 0xffU;
    h *= kPrime;
  }
  return static_cast<std::size_t>(h);
}

std::size_t hash_string(const std::string& text) {
  std::size_t h = 14695981039346656037ULL;
  for (char c : text) h = mix(h, static_cast<unsigned char>(c));
  return h;
}

bool is_unary(Op op) {
  return op == Op::kNot || op == Op::kNext || op == Op::kFinally || op == Op::kGlobally;
}

const char* operator_text(Op op) {
  switch (op) {
    case Op::kNot: return "!";
    case Op::kNext: return "X";
    case Op::kFinally: return "F";
    case Op::kGlobally: return "G";
    case Op::kAnd: return "&";
    case Op::kOr: return "|";
    case Op::kXor: return "xor";
    case Op::kImplies: return "->";
    case Op::kEquiv: return "<->";
    case Op::kUntil: return "U";
    case Op::kRelease: return "R";
    case Op::kWeakUntil: return "W";
    case Op::kStrongRelease: return "M";
    default: return "?";
  }
}

// A name the parser reads back as a bare proposition: a lowercase letter or '_' first, then
// lowercase letters, digits, '_', '@', '.'; and not a keyword.
bool is_bare_identifier(const std::string& name) {
  if (name.empty() || name == "true" || name == "false" || name == "xor") return false;
  if (!((name[0] >= 'a' && name[0] <= 'z') || name[0] == '_')) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '@' ||
                    c == '.';
    if (!ok) return false;
  }
  return true;
}

void print(const Formula& f, std::string& out) {
  switch (f.op()) {
    case Op::kTrue: out += "true"; return;
    case Op::kFalse: out += "false"; return;
    case Op::kAtom:
      if (is_bare_identifier(f.name())) {
        out += f.name();
      } else {
        out += '"';
        for (char c : f.name()) {
          if (c == '"' || c == '\\') out += '\\';
          out += c;
        }
        out += '"';
      }
      return;
    default: break;
  }
  // Children that are themselves binary get parentheses; prefix operators and leaves do not.
  auto print_operand = [&out](const Formula& child) {
    const bool bare = child.children().empty() || is_unary(child.op());
    if (!bare) out += '(';
    print(child, out);
    if (!bare) out += ')';
  };
  if (is_unary(f.op())) {
    out += operator_text(f.op());
    const Formula& child = *f.child(0);
    if (f.op() != Op::kNot && (child.children().empty() || is_unary(child.op()))) out += ' ';
    print_operand(child);
    return;
  }
  for (size_t i = 0; i < f.children().size(); ++i) {
    if (i > 0) {
      out += ' ';
      out += operator_text(f.op());
      out += ' ';
    }
    print_operand(*f.child(i));
  }
}

std::vector<FormulaPtr> sorted_distinct(std::vector<FormulaPtr> children) {
  std::sort(children.begin(), children.end(), formula_less);
  children.erase(std::unique(children.begin(), children.end(),
                             [](const FormulaPtr& a, const FormulaPtr& b) { return equal(*a, *b); }),
                 children.end());
  return children;
}

// Shared by make_and (absorbing = false, neutral = true) and make_or (the dual).
FormulaPtr make_associative(Op op, std::vector<FormulaPtr> children) {
  const Op absorbing = op == Op::kAnd ? Op::kFalse : Op::kTrue;
  const Op neutral = op == Op::kAnd ? Op::kTrue : Op::kFalse;
  std::vector<FormulaPtr> flat;
  for (FormulaPtr& child : children) {
    if (child->op() == absorbing) return child;
    if (child->op() == neutral) continue;
    if (child->op() == op) {
      flat.insert(flat.end(), child->children().begin(), child->children().end());
    } else {
      flat.push_back(std::move(child));
    }
  }
  flat = sorted_distinct(std::move(flat));
  if (flat.empty()) return make_constant(op == Op::kAnd);
  if (flat.size() == 1) return flat[0];
  return std::make_shared<const Formula>(op, std::string(), std::move(flat));
}

void collect_atoms(const Formula& f, std::set<std::string>& names) {
  if (f.op() == Op::kAtom) names.insert(f.name());
  for (const FormulaPtr& child : f.children()) collect_atoms(*child, names);
}

}  // namespace

Formula::Formula(Op op, std::string name, std::vector<FormulaPtr> children)
    : op_(op), name_(std::move(name)), children_(std::move(children)) {
  hash_ = mix(hash_string(name_), static_cast<std::size_t>(op_));
  size_ = 1;
  for (const FormulaPtr& child : children_) {
    hash_ = mix(hash_, child->hash_);
    size_ += child->size_;
  }
}

std::string Formula::to_string() const {
  std::string out;
  print(*this, out);
  return out;
}

bool equal(const Formula& a, const Formula& b) {
  if (&a == &b) return true;
  if (a.hash() != b.hash() || a.op() != b.op() || a.name() != b.name() ||
      a.children().size() != b.children().size())
    return false;
  for (size_t i = 0; i < a.children().size(); ++i)
    if (!equal(*a.child(i), *b.child(i))) return false;
  return true;
}

bool formula_less(const FormulaPtr& a, const FormulaPtr& b) {
  if (a.get() == b.get()) return false;
  // Smaller formulas first keeps printed conjunctions readable ("a & G b" rather than "G b & a").
  if (a->size() != b->size()) return a->size() < b->size();
  if (a->hash() != b->hash()) return a->hash() < b->hash();
  if (a->op() != b->op()) return a->op() < b->op();
  if (a->name() != b->name()) return a->name() < b->name();
  if (a->children().size() != b->children().size())
    return a->children().size() < b->children().size();
  for (size_t i = 0; i < a->children().size(); ++i) {
    if (formula_less(a->child(i), b->child(i))) return true;
    if (formula_less(b->child(i), a->child(i))) return false;
  }
  return false;
}

FormulaPtr make_true() {
  static const FormulaPtr value = std::make_shared<const Formula>(Op::kTrue, "", std::vector<FormulaPtr>{});
  return value;
}

FormulaPtr make_false() {
  static const FormulaPtr value = std::make_shared<const Formula>(Op::kFalse, "", std::vector<FormulaPtr>{});
  return value;
}

FormulaPtr make_constant(bool value) { return value ? make_true() : make_false(); }

FormulaPtr make_atom(std::string name) {
  return std::make_shared<const Formula>(Op::kAtom, std::move(name), std::vector<FormulaPtr>{});
}

FormulaPtr make_unary(Op op, FormulaPtr child) {
  FERRY_CHECK(is_unary(op));
  if (op == Op::kNot) {
    if (child->op() == Op::kTrue) return make_false();
    if (child->op() == Op::kFalse) return make_true();
    if (child->op() == Op::kNot) return child->child(0);
  }
  return std::make_shared<const Formula>(op, "", std::vector<FormulaPtr>{std::move(child)});
}

FormulaPtr make_binary(Op op, FormulaPtr left, FormulaPtr right) {
  if (op == Op::kAnd) return make_and(std::move(left), std::move(right));
  if (op == Op::kOr) return make_or(std::move(left), std::move(right));
  FERRY_CHECK(!is_unary(op) && op != Op::kTrue && op != Op::kFalse && op != Op::kAtom);
  return std::make_shared<const Formula>(op, "",
                                         std::vector<FormulaPtr>{std::move(left), std::move(right)});
}

FormulaPtr make_and(std::vector<FormulaPtr> children) {
  return make_associative(Op::kAnd, std::move(children));
}
FormulaPtr make_or(std::vector<FormulaPtr> children) {
  return make_associative(Op::kOr, std::move(children));
}
FormulaPtr make_and(FormulaPtr a, FormulaPtr b) {
  return make_and(std::vector<FormulaPtr>{std::move(a), std::move(b)});
}
FormulaPtr make_or(FormulaPtr a, FormulaPtr b) {
  return make_or(std::vector<FormulaPtr>{std::move(a), std::move(b)});
}

std::vector<std::string> atomic_propositions(const FormulaPtr& f) {
  std::set<std::string> names;
  collect_atoms(*f, names);
  return {names.begin(), names.end()};
}

std::string Diagnostic::to_string() const {
  return std::to_string(line) + ":" + std::to_string(column) + ": " + message;
}

}  // namespace ferry::ltl
