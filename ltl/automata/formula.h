#pragma once
// LTL formulas: an immutable abstract syntax tree whose nodes are shared (std::shared_ptr to const)
// and carry a structural hash, so that equal subformulas compare in O(1) on the common path and can
// key hash maps (the translator identifies automaton states with formulas).
//
// The parser reads Spot syntax (G F X U R W M, ! & && | || -> <-> xor ^, true false 1 0,
// "quoted" propositions) and Spin syntax ([] <> V, the same Boolean operators), with Spot's
// precedences, from lowest to highest: -> and <-> (right associative), |, xor, &,
// U R W M V (right associative), then the prefix operators ! X F G [] <>.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ferry::ltl {

enum class Op : std::uint8_t {
  kTrue,
  kFalse,
  kAtom,
  kNot,
  kNext,           ///< X f
  kFinally,        ///< F f
  kGlobally,       ///< G f
  kAnd,            ///< n-ary, flattened, children sorted and distinct
  kOr,             ///< n-ary, flattened, children sorted and distinct
  kXor,            ///< binary
  kImplies,        ///< binary
  kEquiv,          ///< binary
  kUntil,          ///< f U g: g eventually holds and f holds until then
  kRelease,        ///< f R g: g holds up to and including the first position where f holds (if any)
  kWeakUntil,      ///< f W g = (f U g) | G f
  kStrongRelease,  ///< f M g = (f R g) & F f
};

class Formula;
using FormulaPtr = std::shared_ptr<const Formula>;

/// One node of an LTL formula. Build formulas with the factory functions below; they keep And/Or
/// flat, sorted and free of duplicates and of the neutral constant, so that syntactically equal
/// conjunctions are one value.
class Formula {
 public:
  Op op() const { return op_; }
  /// The proposition name (kAtom only).
  const std::string& name() const { return name_; }
  const std::vector<FormulaPtr>& children() const { return children_; }
  const FormulaPtr& child(size_t i) const { return children_[i]; }
  /// Structural hash (equal formulas have equal hashes; deterministic across runs).
  std::size_t hash() const { return hash_; }
  /// Number of nodes of the tree.
  int size() const { return size_; }
  bool is_constant() const { return op_ == Op::kTrue || op_ == Op::kFalse; }
  /// A proposition or a negated proposition.
  bool is_literal() const {
    return op_ == Op::kAtom || (op_ == Op::kNot && children_[0]->op_ == Op::kAtom);
  }
  /// Spot syntax, fully parenthesized where precedence could be in doubt; propositions that are not
  /// plain lowercase identifiers are double-quoted. parse_formula(to_string()) gives back the same
  /// formula.
  std::string to_string() const;

  // Construction goes through the factories (make_*), which need this constructor.
  Formula(Op op, std::string name, std::vector<FormulaPtr> children);

 private:
  Op op_;
  std::string name_;
  std::vector<FormulaPtr> children_;
  std::size_t hash_;
  int size_;
};

/// Structural equality (pointer-equal or same operator, name and children).
bool equal(const Formula& a, const Formula& b);
/// A strict total order on formulas (by hash, then structure); used to sort And/Or children.
bool formula_less(const FormulaPtr& a, const FormulaPtr& b);

struct FormulaHash {
  std::size_t operator()(const FormulaPtr& f) const { return f->hash(); }
};
struct FormulaEqual {
  bool operator()(const FormulaPtr& a, const FormulaPtr& b) const { return equal(*a, *b); }
};

FormulaPtr make_true();
FormulaPtr make_false();
FormulaPtr make_constant(bool value);
FormulaPtr make_atom(std::string name);
/// Unary operators (kNot, kNext, kFinally, kGlobally). No simplification beyond !!f = f,
/// !true = false and !false = true.
FormulaPtr make_unary(Op op, FormulaPtr child);
/// Binary operators (kXor … kStrongRelease); And/Or are forwarded to make_and/make_or.
FormulaPtr make_binary(Op op, FormulaPtr left, FormulaPtr right);
/// Conjunction: flattens nested conjunctions, drops `true`, returns `false` if a child is `false`,
/// sorts and removes duplicates; a single child is returned as is, none gives `true`.
FormulaPtr make_and(std::vector<FormulaPtr> children);
/// Disjunction, the dual of make_and.
FormulaPtr make_or(std::vector<FormulaPtr> children);
FormulaPtr make_and(FormulaPtr a, FormulaPtr b);
FormulaPtr make_or(FormulaPtr a, FormulaPtr b);

/// The distinct proposition names of `f`, sorted.
std::vector<std::string> atomic_propositions(const FormulaPtr& f);

/// A located parse problem. Line and column are 1-based; column counts bytes.
struct Diagnostic {
  int line = 1;
  int column = 1;
  std::string message;
  /// "line:column: message"
  std::string to_string() const;
};

struct ParseResult {
  std::optional<FormulaPtr> formula;  ///< set iff diagnostics is empty
  std::vector<Diagnostic> diagnostics;
};

/// The deepest nesting of operators and parentheses the parser accepts; deeper input gives a
/// diagnostic instead of exhausting the stack.
inline constexpr int kMaxFormulaNesting = 1000;

/// Parses Spot or Spin syntax (both may be mixed). Never throws on bad input: problems come back
/// as diagnostics, e.g. `G (a & ` gives "1:8: expected formula".
ParseResult parse_formula(std::string_view text);

}  // namespace ferry::ltl
