#include "ltl/automata/rewrite.h"

#include <memory>
#include <unordered_map>

#include "common/errors.h"

namespace ferry::ltl {
namespace {

FormulaPtr nnf(const FormulaPtr& f, bool negated) {
  auto sub = [negated](const FormulaPtr& g) { return nnf(g, negated); };
  auto neg = [](const FormulaPtr& g) { return nnf(g, true); };
  auto pos = [](const FormulaPtr& g) { return nnf(g, false); };
  const auto& c = f->children();
  switch (f->op()) {
    case Op::kTrue:
    case Op::kFalse: return make_constant((f->op() == Op::kTrue) != negated);
    case Op::kAtom: return negated ? make_unary(Op::kNot, f) : f;
    case Op::kNot: return nnf(c[0], !negated);
    case Op::kNext: return make_unary(Op::kNext, sub(c[0]));
    case Op::kFinally: return make_unary(negated ? Op::kGlobally : Op::kFinally, sub(c[0]));
    case Op::kGlobally: return make_unary(negated ? Op::kFinally : Op::kGlobally, sub(c[0]));
    case Op::kAnd:
    case Op::kOr: {
      std::vector<FormulaPtr> children;
      for (const FormulaPtr& child : c) children.push_back(sub(child));
      return (f->op() == Op::kAnd) != negated ? make_and(std::move(children))
                                              : make_or(std::move(children));
    }
    case Op::kImplies:  // a -> b = !a | b
      return negated ? make_and(pos(c[0]), neg(c[1])) : make_or(neg(c[0]), pos(c[1]));
    case Op::kEquiv:
    case Op::kXor: {
      const bool equivalence = (f->op() == Op::kEquiv) != negated;
      return equivalence ? make_or(make_and(pos(c[0]), pos(c[1])), make_and(neg(c[0]), neg(c[1])))
                         : make_or(make_and(pos(c[0]), neg(c[1])), make_and(neg(c[0]), pos(c[1])));
    }
    case Op::kUntil:
      return make_binary(negated ? Op::kRelease : Op::kUntil, sub(c[0]), sub(c[1]));
    case Op::kRelease:
      return make_binary(negated ? Op::kUntil : Op::kRelease, sub(c[0]), sub(c[1]));
    case Op::kWeakUntil:  // a W b = b R (a | b);  !(a W b) = !b U (!a & !b)
      return negated ? make_binary(Op::kUntil, neg(c[1]), make_and(neg(c[0]), neg(c[1])))
                     : make_binary(Op::kRelease, pos(c[1]), make_or(pos(c[0]), pos(c[1])));
    case Op::kStrongRelease:  // a M b = b U (a & b);  !(a M b) = !b R (!a | !b)
      return negated ? make_binary(Op::kRelease, neg(c[1]), make_or(neg(c[0]), neg(c[1])))
                     : make_binary(Op::kUntil, pos(c[1]), make_and(pos(c[0]), pos(c[1])));
  }
  FERRY_CHECK(false);
  return f;
}

bool is_suspendable(const FormulaPtr& f) { return is_eventual(f) && is_universal(f); }

bool has_eventuality(const FormulaPtr& f) {
  if (f->op() == Op::kFinally || f->op() == Op::kUntil) return true;
  for (const FormulaPtr& child : f->children())
    if (has_eventuality(child)) return true;
  return false;
}

bool complementary_literals(const FormulaPtr& a, const FormulaPtr& b) {
  if (!a->is_literal() || !b->is_literal() || a->op() == b->op()) return false;
  const FormulaPtr& atom_a = a->op() == Op::kAtom ? a : a->child(0);
  const FormulaPtr& atom_b = b->op() == Op::kAtom ? b : b->child(0);
  return equal(*atom_a, *atom_b);
}

// The rewriting rules, applied bottom-up by Simplifier::run to children already simplified.
// Each make_* returns a simplified formula equivalent to the operator applied to its arguments.
FormulaPtr make_next(const FormulaPtr& a);
FormulaPtr make_finally(bool conservative, const FormulaPtr& a);
FormulaPtr make_globally(bool conservative, const FormulaPtr& a);
FormulaPtr make_conjunction(bool conservative, std::vector<FormulaPtr> children);
FormulaPtr make_disjunction(bool conservative, std::vector<FormulaPtr> children);

FormulaPtr make_next(const FormulaPtr& a) {
  if (a->is_constant() || is_suspendable(a)) return a;  // X s = s when s = F s = G s
  return make_unary(Op::kNext, a);
}

FormulaPtr make_finally(bool conservative, const FormulaPtr& a) {
  if (is_eventual(a)) return a;  // includes constants, F F b = F b, F G F b = G F b
  switch (a->op()) {
    case Op::kNext: return make_next(make_finally(conservative, a->child(0)));  // F X b = X F b
    case Op::kUntil: return make_finally(conservative, a->child(1));             // F(b U c) = F c
    case Op::kAnd: {
      // F(b & s) = F b & s for suspendable s; F(u1 & u2) = F u1 & F u2 for universal u1, u2.
      std::vector<FormulaPtr> kept, moved_out;
      bool all_universal = true;
      for (const FormulaPtr& child : a->children()) {
        (is_suspendable(child) ? moved_out : kept).push_back(child);
        all_universal = all_universal && is_universal(child);
      }
      if (all_universal) {
        for (const FormulaPtr& child : kept) moved_out.push_back(make_finally(conservative, child));
        return make_conjunction(conservative, std::move(moved_out));
      }
      if (moved_out.empty()) break;
      moved_out.push_back(make_finally(conservative, make_and(std::move(kept))));
      return make_conjunction(conservative, std::move(moved_out));
    }
    case Op::kGlobally: {
      const FormulaPtr& b = a->child(0);
      if (b->op() == Op::kNext) return make_finally(conservative, make_globally(conservative, b->child(0)));  // FGX c = FG c
      if (b->op() == Op::kOr) {
        // F G(c | u) = F G c | F u for universal u.
        std::vector<FormulaPtr> kept, moved_out;
        for (const FormulaPtr& child : b->children())
          (is_universal(child) ? moved_out : kept).push_back(child);
        if (moved_out.empty() || kept.empty()) break;
        for (FormulaPtr& u : moved_out) u = make_finally(conservative, u);
        moved_out.push_back(make_finally(conservative, make_globally(conservative, make_or(std::move(kept)))));
        return make_disjunction(conservative, std::move(moved_out));
      }
      break;
    }
    default: break;
  }
  return make_unary(Op::kFinally, a);
}

FormulaPtr make_globally(bool conservative, const FormulaPtr& a) {
  if (is_universal(a)) return a;  // includes constants, G G b = G b, G F G b = F G b
  switch (a->op()) {
    case Op::kNext: return make_next(make_globally(conservative, a->child(0)));  // G X b = X G b
    case Op::kRelease: return make_globally(conservative, a->child(1));          // G(b R c) = G c
    case Op::kAnd: {                                               // G(b & c) = G b & G c
      std::vector<FormulaPtr> children;
      for (const FormulaPtr& child : a->children()) children.push_back(make_globally(conservative, child));
      return make_conjunction(conservative, std::move(children));
    }
    case Op::kOr: {
      // G(b | s) = G b | s for suspendable s; G(e1 | e2) = G e1 | G e2 for eventual e1, e2.
      std::vector<FormulaPtr> kept, moved_out;
      bool all_eventual = true;
      for (const FormulaPtr& child : a->children()) {
        (is_suspendable(child) ? moved_out : kept).push_back(child);
        all_eventual = all_eventual && is_eventual(child);
      }
      if (all_eventual) {
        for (const FormulaPtr& child : kept) moved_out.push_back(make_globally(conservative, child));
        return make_disjunction(conservative, std::move(moved_out));
      }
      if (moved_out.empty()) break;
      moved_out.push_back(make_globally(conservative, make_or(std::move(kept))));
      return make_disjunction(conservative, std::move(moved_out));
    }
    case Op::kFinally: {
      const FormulaPtr& b = a->child(0);
      if (b->op() == Op::kNext) return make_globally(conservative, make_finally(conservative, b->child(0)));  // GFX c = GF c
      if (b->op() == Op::kAnd) {
        // G F(c & e) = G F c & G e for eventual e (G e = G F e): the paper's
        // G F(red & F blue) becomes G F red & G F blue. Dually G F(c & u) = G F c & F u for
        // universal u (F u = F G u).
        std::vector<FormulaPtr> kept, moved_out;
        for (const FormulaPtr& child : b->children()) {
          if (is_eventual(child)) {
            moved_out.push_back(make_globally(conservative, child));
          } else if (is_universal(child)) {
            moved_out.push_back(make_finally(conservative, child));
          } else {
            kept.push_back(child);
          }
        }
        if (moved_out.empty() || kept.empty()) break;
        moved_out.push_back(make_globally(conservative, make_finally(conservative, make_and(std::move(kept)))));
        return make_conjunction(conservative, std::move(moved_out));
      }
      break;
    }
    default: break;
  }
  return make_unary(Op::kGlobally, a);
}

FormulaPtr make_until(bool conservative, const FormulaPtr& a, const FormulaPtr& b) {
  if (b->is_constant() || is_eventual(b)) return b;  // a U e = e
  if (a->op() == Op::kFalse) return b;
  if (a->op() == Op::kTrue) return make_finally(conservative, b);
  if (syntactically_implies(a, b)) return b;  // covers a U a = a
  // e U b = F b for eventual e implied by b: where b holds, e holds, and so at every earlier step
  // (e = F e); e.g. a M F c = F c U (a & F c) = F(a & F c).
  if (is_eventual(a) && syntactically_implies(b, a)) return make_finally(conservative, b);
  if (a->op() == Op::kNext && b->op() == Op::kNext)
    return make_next(make_until(conservative, a->child(0), b->child(0)));
  return make_binary(Op::kUntil, a, b);
}

FormulaPtr make_release(bool conservative, const FormulaPtr& a, const FormulaPtr& b) {
  if (b->is_constant() || is_universal(b)) return b;  // a R u = u
  if (a->op() == Op::kTrue) return b;
  if (a->op() == Op::kFalse) return make_globally(conservative, b);
  if (syntactically_implies(b, a)) return b;  // covers a R a = a
  // u R b = G b for universal u implying b (the dual of e U b = F b above): once u holds it holds
  // forever, and b with it.
  if (is_universal(a) && syntactically_implies(a, b)) return make_globally(conservative, b);
  if (a->op() == Op::kNext && b->op() == Op::kNext)
    return make_next(make_release(conservative, a->child(0), b->child(0)));
  return make_binary(Op::kRelease, a, b);
}

// In a tableau state, dropping a conjunct `implied` because `keeper` implies it is safe for the
// acceptance condition only if no eventuality of `implied` can end up postponed forever: either
// `implied` has no eventuality, or `keeper` is suspendable (it re-expands its eventualities at
// every step, e.g. G F b absorbing F b). Counter-example otherwise: X F a & (b R X X F a) would
// become b R X X F a, whose F a stays behind an X at every step and is never promised.
bool may_absorb_obligation(const FormulaPtr& keeper, const FormulaPtr& implied) {
  return !has_eventuality(implied) || is_suspendable(keeper);
}

// The propositions of f as bits (hash mod 64) and whether f contains true or false. Every
// derivation of syntactically_implies(a, b) ends in equal subformulas or in a constant, so when
// neither contains a constant and their bits are disjoint, a cannot imply b: the test is skipped.
struct AtomSketch {
  std::uint64_t atoms = 0;
  bool constant = false;
};
AtomSketch sketch(const Formula& f) {
  AtomSketch result;
  if (f.op() == Op::kAtom) result.atoms = std::uint64_t{1} << (f.hash() % 64);
  result.constant = f.is_constant();
  for (const FormulaPtr& child : f.children()) {
    const AtomSketch below = sketch(*child);
    result.atoms |= below.atoms;
    result.constant = result.constant || below.constant;
  }
  return result;
}
bool may_imply(const AtomSketch& a, const AtomSketch& b) { return a.constant || b.constant || (a.atoms & b.atoms) != 0; }

// G a | (a U b) = a W b = b R (a | b), and dually F a & (a R b) = a M b = b U (a & b) (Babiak et
// al. 2012): one state less, as the operands share their obligations.
void merge_weak_operators(bool is_and, std::vector<FormulaPtr>& operands) {
  const Op unary = is_and ? Op::kFinally : Op::kGlobally;
  const Op binary = is_and ? Op::kRelease : Op::kUntil;
  for (size_t i = 0; i < operands.size(); ++i) {
    if (operands[i]->op() != unary) continue;
    const FormulaPtr& a = operands[i]->child(0);
    for (size_t j = 0; j < operands.size(); ++j) {
      if (operands[j]->op() != binary || !equal(*operands[j]->child(0), *a)) continue;
      const FormulaPtr b = operands[j]->child(1);
      operands[j] = is_and ? make_binary(Op::kUntil, b, make_and(a, b))
                           : make_binary(Op::kRelease, b, make_or(a, b));
      operands.erase(operands.begin() + static_cast<std::ptrdiff_t>(i));
      --i;
      break;
    }
  }
}

// Shared by conjunction and disjunction. For a conjunction (is_and): complementary literals give
// false, a child implied by another child is dropped, X b & X c = X(b & c). Dually for a
// disjunction.
FormulaPtr make_junction(bool conservative, bool is_and, std::vector<FormulaPtr> children) {
  FormulaPtr joined = is_and ? make_and(std::move(children)) : make_or(std::move(children));
  const Op op = is_and ? Op::kAnd : Op::kOr;
  if (joined->op() != op) return joined;
  const std::vector<FormulaPtr>& all = joined->children();
  std::vector<AtomSketch> sketches;
  for (const FormulaPtr& child : all) sketches.push_back(sketch(*child));
  std::vector<FormulaPtr> kept;
  std::vector<FormulaPtr> next_operands;
  for (size_t i = 0; i < all.size(); ++i) {
    bool redundant = false;
    for (size_t j = 0; j < all.size() && !redundant; ++j) {
      if (i == j) continue;
      if (complementary_literals(all[i], all[j])) return make_constant(!is_and);
      if (!may_imply(sketches[i], sketches[j])) continue;  // the relation is symmetric
      // all[j] makes all[i] redundant; on mutual implication keep the earlier one.
      const bool dominates = is_and ? syntactically_implies(all[j], all[i]) &&
                                          (!conservative || may_absorb_obligation(all[j], all[i]))
                                    : syntactically_implies(all[i], all[j]);
      const bool mutual = is_and ? syntactically_implies(all[i], all[j])
                                 : syntactically_implies(all[j], all[i]);
      redundant = dominates && (!mutual || j < i);
    }
    if (redundant) continue;
    if (all[i]->op() == Op::kNext) {
      next_operands.push_back(all[i]->child(0));
    } else {
      kept.push_back(all[i]);
    }
  }
  merge_weak_operators(is_and, kept);
  // F G b & F G c = F G(b & c) and G F b | G F c = G F(b | c): one component instead of a
  // product of them. Built directly; the G/F rules would distribute them apart again.
  const Op outer = is_and ? Op::kFinally : Op::kGlobally;
  const Op inner = is_and ? Op::kGlobally : Op::kFinally;
  std::vector<FormulaPtr> merged_operands;
  for (auto it = kept.begin(); it != kept.end();) {
    if ((*it)->op() == outer && (*it)->child(0)->op() == inner) {
      merged_operands.push_back((*it)->child(0)->child(0));
      it = kept.erase(it);
    } else {
      ++it;
    }
  }
  // F b | F c = F(b | c) (one eventuality instead of two; for F G b | F G c one component that
  // leaves for G b or G c).
  if (!is_and) {
    std::vector<FormulaPtr> eventually_operands;
    for (auto it = kept.begin(); it != kept.end();) {
      if ((*it)->op() == Op::kFinally) {
        eventually_operands.push_back((*it)->child(0));
        it = kept.erase(it);
      } else {
        ++it;
      }
    }
    if (eventually_operands.size() == 1) {
      kept.push_back(make_unary(Op::kFinally, eventually_operands[0]));
    } else if (eventually_operands.size() > 1) {
      kept.push_back(make_unary(Op::kFinally, make_or(std::move(eventually_operands))));
    }
  }
  if (merged_operands.size() == 1) {
    kept.push_back(make_unary(outer, make_unary(inner, merged_operands[0])));
  } else if (merged_operands.size() > 1) {
    FormulaPtr joined_operands = is_and ? make_and(std::move(merged_operands))
                                        : make_or(std::move(merged_operands));
    kept.push_back(make_unary(outer, make_unary(inner, joined_operands)));
  }
  if (next_operands.size() == 1) {
    kept.push_back(make_next(next_operands[0]));
  } else if (next_operands.size() > 1) {
    kept.push_back(make_next(make_junction(conservative, is_and, std::move(next_operands))));
  }
  FormulaPtr result = is_and ? make_and(std::move(kept)) : make_or(std::move(kept));
  return result;
}

FormulaPtr make_conjunction(bool conservative, std::vector<FormulaPtr> children) {
  return make_junction(conservative, true, std::move(children));
}
FormulaPtr make_disjunction(bool conservative, std::vector<FormulaPtr> children) {
  return make_junction(conservative, false, std::move(children));
}

}  // namespace

// Declared in rewrite.h for StateSimplifier; its memo keeps every rewritten subformula.
class Simplifier {
 public:
  explicit Simplifier(bool conservative) : conservative_(conservative) {}

  FormulaPtr run(const FormulaPtr& f) {
    auto found = memo_.find(f);
    if (found != memo_.end()) return found->second;
    FormulaPtr result = rewrite_once(f);
    // The rules can enable each other (e.g. a merged X exposes a new F X); iterate to a fixpoint,
    // which exists because no rule makes a formula larger except by bounded distribution.
    for (int round = 0; round < 8; ++round) {
      FormulaPtr again = rewrite_once(result);
      if (equal(*again, *result)) break;
      result = again;
    }
    memo_.emplace(f, result);
    return result;
  }

 private:
  FormulaPtr rewrite_once(const FormulaPtr& f) {
    const auto& c = f->children();
    switch (f->op()) {
      case Op::kTrue:
      case Op::kFalse:
      case Op::kAtom:
      case Op::kNot: return f;  // NNF: negation only on atoms
      case Op::kNext: return make_next(run(c[0]));
      case Op::kFinally: return make_finally(conservative_, run(c[0]));
      case Op::kGlobally: return make_globally(conservative_, run(c[0]));
      case Op::kUntil: return make_until(conservative_, run(c[0]), run(c[1]));
      case Op::kRelease: return make_release(conservative_, run(c[0]), run(c[1]));
      case Op::kAnd:
      case Op::kOr: {
        std::vector<FormulaPtr> children;
        for (const FormulaPtr& child : c) children.push_back(run(child));
        return make_junction(conservative_, f->op() == Op::kAnd, std::move(children));
      }
      default: FERRY_CHECK(false && "simplify expects negation normal form"); return f;
    }
  }

  const bool conservative_;
  std::unordered_map<FormulaPtr, FormulaPtr, FormulaHash, FormulaEqual> memo_;
};

namespace {
// Whether f is in negation normal form already (then NNF is f itself, without a copy).
bool in_negation_normal_form(const Formula& f) {
  switch (f.op()) {
    case Op::kTrue:
    case Op::kFalse:
    case Op::kAtom: return true;
    case Op::kNot: return f.child(0)->op() == Op::kAtom;
    case Op::kNext:
    case Op::kFinally:
    case Op::kGlobally:
    case Op::kUntil:
    case Op::kRelease:
    case Op::kAnd:
    case Op::kOr:
      for (const FormulaPtr& child : f.children())
        if (!in_negation_normal_form(*child)) return false;
      return true;
    default: return false;
  }
}
}  // namespace

FormulaPtr negation_normal_form(const FormulaPtr& f) { return in_negation_normal_form(*f) ? f : nnf(f, false); }
FormulaPtr negated_normal_form(const FormulaPtr& f) { return nnf(f, true); }

FormulaPtr simplify(const FormulaPtr& f) {
  Simplifier simplifier(false);
  return simplifier.run(negation_normal_form(f));
}

StateSimplifier::StateSimplifier() : simplifier_(std::make_unique<Simplifier>(true)) {}
StateSimplifier::~StateSimplifier() = default;
FormulaPtr StateSimplifier::operator()(const FormulaPtr& f) { return simplifier_->run(negation_normal_form(f)); }

FormulaPtr simplify_state(const FormulaPtr& f) { return StateSimplifier()(f); }

bool is_eventual(const FormulaPtr& f) {
  switch (f->op()) {
    case Op::kTrue:
    case Op::kFalse:
    case Op::kFinally: return true;
    case Op::kNext:
    case Op::kGlobally: return is_eventual(f->child(0));
    case Op::kUntil: return is_eventual(f->child(1));
    case Op::kAnd:
    case Op::kOr:
      for (const FormulaPtr& child : f->children())
        if (!is_eventual(child)) return false;
      return true;
    default: return false;
  }
}

bool is_universal(const FormulaPtr& f) {
  switch (f->op()) {
    case Op::kTrue:
    case Op::kFalse:
    case Op::kGlobally: return true;
    case Op::kNext:
    case Op::kFinally: return is_universal(f->child(0));
    case Op::kRelease: return is_universal(f->child(1));
    case Op::kAnd:
    case Op::kOr:
      for (const FormulaPtr& child : f->children())
        if (!is_universal(child)) return false;
      return true;
    default: return false;
  }
}

bool syntactically_implies(const FormulaPtr& f, const FormulaPtr& g) {
  if (equal(*f, *g) || g->op() == Op::kTrue || f->op() == Op::kFalse) return true;
  if (f->op() == Op::kTrue || g->op() == Op::kFalse) return false;
  // Exact decompositions first.
  if (f->op() == Op::kOr) {
    for (const FormulaPtr& child : f->children())
      if (!syntactically_implies(child, g)) return false;
    return true;
  }
  if (g->op() == Op::kAnd) {
    for (const FormulaPtr& child : g->children())
      if (!syntactically_implies(f, child)) return false;
    return true;
  }
  if (f->op() == Op::kAnd)
    for (const FormulaPtr& child : f->children())
      if (syntactically_implies(child, g)) return true;
  if (g->op() == Op::kOr)
    for (const FormulaPtr& child : g->children())
      if (syntactically_implies(f, child)) return true;

  switch (g->op()) {
    case Op::kFinally: {
      const FormulaPtr& g1 = g->child(0);
      if (syntactically_implies(f, g1)) return true;
      if (f->op() == Op::kFinally && syntactically_implies(f->child(0), g1)) return true;
      if (f->op() == Op::kNext && syntactically_implies(f->child(0), g)) return true;
      if (f->op() == Op::kUntil && syntactically_implies(f->child(1), g)) return true;
      break;
    }
    case Op::kGlobally:
      if (f->op() == Op::kGlobally && syntactically_implies(f->child(0), g->child(0))) return true;
      break;
    case Op::kUntil:
      if (syntactically_implies(f, g->child(1))) return true;
      if (f->op() == Op::kUntil && syntactically_implies(f->child(0), g->child(0)) &&
          syntactically_implies(f->child(1), g->child(1)))
        return true;
      break;
    case Op::kRelease:
      if (syntactically_implies(f, g->child(0)) && syntactically_implies(f, g->child(1)))
        return true;
      if (f->op() == Op::kRelease && syntactically_implies(f->child(0), g->child(0)) &&
          syntactically_implies(f->child(1), g->child(1)))
        return true;
      if (f->op() == Op::kGlobally && syntactically_implies(f->child(0), g->child(1))) return true;
      break;
    case Op::kNext:
      if (f->op() == Op::kNext && syntactically_implies(f->child(0), g->child(0))) return true;
      if (f->op() == Op::kGlobally && syntactically_implies(f, g->child(0))) return true;
      break;
    default: break;
  }
  switch (f->op()) {
    case Op::kGlobally: return syntactically_implies(f->child(0), g);
    case Op::kRelease: return syntactically_implies(f->child(1), g);
    case Op::kUntil:
      return syntactically_implies(f->child(0), g) && syntactically_implies(f->child(1), g);
    default: return false;
  }
}

}  // namespace ferry::ltl
