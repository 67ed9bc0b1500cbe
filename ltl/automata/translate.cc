#include "ltl/automata/translate.h"

#include <algorithm>
#include <deque>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "common/errors.h"
#include "ltl/automata/containment.h"
#include "ltl/automata/guard_algebra.h"
#include "ltl/automata/reduce.h"
#include "ltl/automata/rewrite.h"
#include "ltl/automata/wdba.h"

namespace ferry::ltl {
namespace {

constexpr int kMaxAcceptanceSets = 32;
// The budget's edges: 16 per state of TranslateOptions::max_states (F p1 & … & F pn has 3^n edges:
// n = 10 fits 4096 × 16, n = 11 does not; reducing 3^11 edges takes tens of seconds).
constexpr int kEdgesPerStateOfBudget = 16;

/// One disjunct of a formula's expansion: letter ∧ X(∧ next), postponing the eventualities in
/// `promises` (bit k: acceptance set k is missed by the edge).
struct Term {
  Cube letter;
  std::vector<FormulaPtr> next;  ///< sorted by formula_less, distinct
  std::uint32_t promises = 0;
};

std::vector<FormulaPtr> merge_next(const std::vector<FormulaPtr>& a,
                                   const std::vector<FormulaPtr>& b) {
  std::vector<FormulaPtr> merged;
  std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(merged), formula_less);
  merged.erase(std::unique(merged.begin(), merged.end(),
                           [](const FormulaPtr& x, const FormulaPtr& y) { return equal(*x, *y); }),
               merged.end());
  return merged;
}

bool next_subset(const std::vector<FormulaPtr>& small, const std::vector<FormulaPtr>& large) {
  return std::includes(large.begin(), large.end(), small.begin(), small.end(), formula_less);
}

// Term b makes term a useless: b reads more letters, owes less and postpones less.
bool dominates(const Term& b, const Term& a) {
  return cube_implies(a.letter, b.letter) && (b.promises & ~a.promises) == 0 &&
         next_subset(b.next, a.next);
}

std::vector<Term> prune(std::vector<Term> terms) {
  std::vector<bool> dominated(terms.size(), false);
  for (size_t i = 0; i < terms.size(); ++i) {
    for (size_t j = 0; j < terms.size() && !dominated[i]; ++j) {
      if (i == j || !dominates(terms[j], terms[i])) continue;
      // Mutually dominating terms are equal: keep the first.
      dominated[i] = !dominates(terms[i], terms[j]) || j < i;
    }
  }
  std::vector<Term> kept;
  for (size_t i = 0; i < terms.size(); ++i)
    if (!dominated[i]) kept.push_back(std::move(terms[i]));
  return kept;
}

std::vector<Term> product(const std::vector<Term>& a, const std::vector<Term>& b) {
  std::vector<Term> result;
  for (const Term& x : a) {
    for (const Term& y : b) {
      auto letter = conjoin(x.letter, y.letter);
      if (!letter) continue;
      result.push_back(Term{*letter, merge_next(x.next, y.next), x.promises | y.promises});
    }
  }
  return prune(std::move(result));
}

std::vector<Term> sum(std::vector<Term> a, const std::vector<Term>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return prune(std::move(a));
}

// Formulas quoted in error messages are cut to a readable length.
std::string shortened(const std::string& text) {
  constexpr size_t kMaxQuoted = 80;
  return text.size() <= kMaxQuoted ? text : text.substr(0, kMaxQuoted) + "…";
}

class Translator {
 public:
  Translator(const FormulaPtr& formula, const TranslateOptions& options)
      : options_(options), source_text_(shortened(formula->to_string())) {
    root_ = !options.simplify            ? negation_normal_form(formula)
            : options.language_simplify ? simplify_by_language(formula)
                                        : simplify(formula);
    const std::vector<std::string> names = atomic_propositions(root_);
    const std::vector<std::string> all_names = atomic_propositions(formula);
    require_input(static_cast<int>(all_names.size()) <= kMaxPropositions,
                  "formula '" + source_text_ + "' uses " +
                      std::to_string(all_names.size()) +
                      " atomic propositions; at most " + std::to_string(kMaxPropositions) +
                      " are supported");
    // Keep every proposition of the input, even those simplified away, so that the automaton's
    // alphabet is the formula's.
    propositions_ = all_names;
    for (size_t i = 0; i < propositions_.size(); ++i) index_[propositions_[i]] = static_cast<int>(i);
    // The root's eventualities all need sets: refuse early rather than after an exponential
    // expansion (promise() checks again for eventualities that only rewritten states bring).
    std::unordered_set<FormulaPtr, FormulaHash, FormulaEqual> goals;
    collect_eventualities(root_, goals);
    require_input(static_cast<int>(goals.size()) <= kMaxAcceptanceSets,
                  "formula '" + source_text_ + "' has " + std::to_string(goals.size()) +
                      " distinct eventualities; at most " + std::to_string(kMaxAcceptanceSets) +
                      " acceptance sets are supported");
  }

  const FormulaPtr& root() const { return root_; }

  Automaton run() {
    Automaton tgba;
    tgba.propositions = propositions_;
    tgba.name = root_->to_string();

    std::unordered_map<FormulaPtr, int, FormulaHash, FormulaEqual> state_of;
    std::vector<FormulaPtr> formula_of;
    std::deque<int> to_expand;
    auto state_for = [&](const FormulaPtr& f) {
      auto [it, inserted] = state_of.emplace(f, static_cast<int>(formula_of.size()));
      if (inserted) {
        require_within_budget(static_cast<int>(formula_of.size()) + 1, options_.max_states,
                              "automaton states");
        formula_of.push_back(f);
        tgba.out.emplace_back();
        to_expand.push_back(it->second);
      }
      return it->second;
    };
    tgba.initial_state = state_for(root_);
    int num_edges = 0;
    while (!to_expand.empty()) {
      const int state = to_expand.front();
      to_expand.pop_front();
      // Edges with equal target and promises share one guard.
      std::map<std::pair<int, std::uint32_t>, Guard> edges;
      for (const Term& term : expand(formula_of[state])) {
        FormulaPtr successor = make_and(options_.simplify ? without_recurring_eventualities(term.next) : term.next);
        if (options_.simplify) successor = simplify_state_(successor);
        if (successor->op() == Op::kFalse) continue;
        const int target = state_for(successor);
        edges[{target, term.promises}].cubes.push_back(term.letter);
      }
      num_edges += static_cast<int>(edges.size());
      require_within_budget(num_edges, kEdgesPerStateOfBudget * options_.max_states, "automaton edges");
      for (auto& [key, guard] : edges)
        // The promises sit in `marks` until the number of sets is known (below).
        tgba.out[state].push_back(Transition{key.first, simplify_guard(std::move(guard)), key.second});
    }
    // Eventualities get their sets as the expansion meets them (rewritten states can bring new
    // ones), so promises turn into marks only now: an edge is in set k unless it postpones k.
    tgba.num_acceptance_sets = static_cast<int>(eventualities_.size());
    const std::uint32_t all_marks = static_cast<std::uint32_t>((std::uint64_t{1} << tgba.num_acceptance_sets) - 1);
    for (auto& edges : tgba.out)
      for (Transition& e : edges) e.marks = all_marks & ~e.marks;
    return tgba;
  }

 private:
  // Drops every F a of a state's conjuncts that also holds G F a: G F a re-expands F a at every step,
  // so simplify_state() would absorb it anyway (may_absorb_obligation), but only after comparing every
  // pair of conjuncts. Done here, all 2^n letters of G F p1 & … & G F pn lead to one successor formula,
  // which the simplifier has seen before.
  static std::vector<FormulaPtr> without_recurring_eventualities(const std::vector<FormulaPtr>& conjuncts) {
    std::unordered_set<FormulaPtr, FormulaHash, FormulaEqual> recurring;
    for (const FormulaPtr& f : conjuncts)
      if (f->op() == Op::kGlobally && f->child(0)->op() == Op::kFinally) recurring.insert(f->child(0));
    if (recurring.empty()) return conjuncts;
    std::vector<FormulaPtr> kept;
    for (const FormulaPtr& f : conjuncts)
      if (!recurring.count(f)) kept.push_back(f);
    return kept;
  }

  static void collect_eventualities(const FormulaPtr& f,
                                    std::unordered_set<FormulaPtr, FormulaHash, FormulaEqual>& goals) {
    if (f->op() == Op::kFinally) goals.insert(f->child(0));
    if (f->op() == Op::kUntil) goals.insert(f->child(1));
    for (const FormulaPtr& child : f->children()) collect_eventualities(child, goals);
  }

  // The acceptance set of eventuality `goal` (b of a U b, F b), created on first use.
  std::uint32_t promise(const FormulaPtr& goal) {
    auto [it, inserted] = set_of_.emplace(goal, static_cast<int>(eventualities_.size()));
    if (inserted) {
      eventualities_.push_back(goal);
      require_input(static_cast<int>(eventualities_.size()) <= kMaxAcceptanceSets,
                    "formula '" + source_text_ + "' needs more than " +
                        std::to_string(kMaxAcceptanceSets) +
                        " acceptance sets (distinct eventualities); simplify it or split it");
    }
    return std::uint32_t{1} << it->second;
  }

  // A formula's expansion has a term per edge of its state: as many as max_states of them stop the
  // translation as surely as that many states (F p1 & … & F pn has 2^n terms at its first state,
  // and pruning them is quadratic).
  std::vector<Term> within_budget(std::vector<Term> terms) const {
    require_within_budget(static_cast<int>(terms.size()), options_.max_states,
                          "edges from one automaton state");
    return terms;
  }

  void require_within_budget(int count, int limit, const std::string& what) const {
    require_input(count <= limit, "formula '" + source_text_ + "' needs more than " +
                                      std::to_string(limit) + " " + what +
                                      " (the translation budget); split it into smaller tasks or "
                                      "simplify it");
  }

  // The expansion f ≡ ∨ (letter ∧ X next), memoized per subformula.
  const std::vector<Term>& expand(const FormulaPtr& f) {
    auto found = expansion_.find(f);
    if (found != expansion_.end()) return found->second;
    std::vector<Term> terms = compute_expansion(f);
    return expansion_.emplace(f, std::move(terms)).first->second;
  }

  std::vector<Term> compute_expansion(const FormulaPtr& f) {
    const auto& c = f->children();
    auto obligation = [](const FormulaPtr& g, std::uint32_t promises) {
      return std::vector<Term>{Term{Cube{}, {g}, promises}};
    };
    switch (f->op()) {
      case Op::kTrue: return {Term{}};
      case Op::kFalse: return {};
      case Op::kAtom: return {Term{Cube{PropSet{1} << index_.at(f->name()), 0}, {}, 0}};
      case Op::kNot: return {Term{Cube{0, PropSet{1} << index_.at(c[0]->name())}, {}, 0}};
      case Op::kAnd: {
        std::vector<Term> terms = {Term{}};
        for (const FormulaPtr& child : c) terms = within_budget(product(terms, expand(child)));
        return terms;
      }
      case Op::kOr: {
        std::vector<Term> terms;
        for (const FormulaPtr& child : c) terms = within_budget(sum(std::move(terms), expand(child)));
        return terms;
      }
      case Op::kNext: return obligation(c[0], 0);
      case Op::kFinally: {  // F b = b | X F b (postponing b)
        // promise() numbers the acceptance sets as it meets eventualities, and so does expand():
        // the order is spelled out, not left to the compiler's order of argument evaluation (which
        // gave other set numbers, and other degeneralized sizes, with clang than with GCC).
        const std::uint32_t postponed = promise(c[0]);
        std::vector<Term> now = expand(c[0]);
        return sum(std::move(now), obligation(f, postponed));
      }
      case Op::kGlobally:  // G b = b & X G b
        return product(expand(c[0]), obligation(f, 0));
      case Op::kUntil: {  // a U b = b | (a & X(a U b)) (postponing b)
        const std::uint32_t postponed = promise(c[1]);  // in this order, as for F above
        std::vector<Term> later = product(expand(c[0]), obligation(f, postponed));
        return sum(expand(c[1]), later);
      }
      case Op::kRelease: {  // a R b = b & (a | X(a R b))
        std::vector<Term> released = sum(expand(c[0]), obligation(f, 0));  // a first, as for F above
        return product(expand(c[1]), released);
      }
      default: FERRY_CHECK(false && "translator expects negation normal form"); return {};
    }
  }

  TranslateOptions options_;
  std::string source_text_;
  FormulaPtr root_;
  std::vector<std::string> propositions_;
  std::map<std::string, int> index_;
  std::vector<FormulaPtr> eventualities_;
  StateSimplifier simplify_state_;  // one for all states: they share their conjuncts
  std::unordered_map<FormulaPtr, int, FormulaHash, FormulaEqual> set_of_;
  std::unordered_map<FormulaPtr, std::vector<Term>, FormulaHash, FormulaEqual> expansion_;
};

// The tableau's TGBA, reduced when options.reduce: the automaton both modes start from, the
// formula, and whether the (rewritten) formula is a syntactic obligation.
struct Tableau {
  Automaton tgba;
  FormulaPtr formula;
  bool obligation = false;
};
Tableau tableau(const FormulaPtr& f, const TranslateOptions& options) {
  Translator translator(f, options);
  Automaton tgba = translator.run();
  return Tableau{options.reduce ? reduce(tgba) : tgba, f, is_syntactic_obligation(translator.root())};
}

// For a formula outside the syntactic obligation class, whose language may still be an
// obligation: the minimized WDBA of its tableau accepts at least the formula's words, so it is
// equivalent iff it accepts none of the negation's (Dax et al. 2007). A negation over the budget
// proves nothing.
bool accepts_only_words_of(const Automaton& wdba, const FormulaPtr& f, const TranslateOptions& options) {
  try {
    return intersection_is_empty(wdba, tableau(negated_normal_form(f), options).tgba);
  } catch (const InputError&) {
    return false;
  }
}

// The BA read as a TGBA with one acceptance set: an edge is in the set iff it leaves an accepting
// state (visiting accepting states infinitely often = taking such edges infinitely often).
Automaton as_transition_based(const Automaton& ba) {
  Automaton tgba = ba;
  tgba.state_based_acceptance = false;
  tgba.accepting.clear();
  tgba.num_acceptance_sets = 1;
  for (int s = 0; s < ba.num_states(); ++s)
    for (Transition& e : tgba.out[s]) e.marks = ba.accepting[s] ? 1U : 0U;
  return tgba;
}

// The degeneralized tableau or, when the formula's language is an obligation (syntactically, or
// as checked against the negation), its minimized weak deterministic automaton when that is smaller.
Automaton ba_of(const Tableau& t, const TranslateOptions& options) {
  Automaton ba = degeneralize(t.tgba);
  if (!options.reduce) return ba;
  ba = reduce(ba);
  if (std::optional<Automaton> wdba = minimize_obligation(t.tgba)) {
    Automaton reduced = reduce(*wdba);
    if (smaller(reduced, ba) && (t.obligation || accepts_only_words_of(reduced, t.formula, options)))
      ba = std::move(reduced);
  }
  return ba;
}

}  // namespace

Translation translate(const FormulaPtr& f, const TranslateOptions& options) {
  const Tableau t = tableau(f, options);
  Automaton ba = ba_of(t, options);
  if (!options.reduce) return Translation{t.tgba, std::move(ba)};
  // The BA is a TGBA too: where degeneralization, WDBA minimization and the BA reductions end
  // smaller (the counter can let simulation merge what the generalized marks keep apart), the
  // TGBA mode returns it.
  Automaton ba_as_tgba = reduce(as_transition_based(ba));
  // The same automaton without its redundant acceptance sets, reduced again (kept unless larger),
  // then with the sets shared between components. The BA above is degeneralized from the one with
  // all sets, as the counter's result depends on them (measured: starting from fewer sets made some
  // BAs larger and none smaller; reducing again after sharing made some TGBAs larger).
  Automaton tgba = t.tgba;
  Automaton fewer_sets = reduce(remove_redundant_acceptance_sets(t.tgba));
  if (!smaller(tgba, fewer_sets)) tgba = std::move(fewer_sets);
  tgba = share_acceptance_sets(tgba);
  return Translation{smaller(ba_as_tgba, tgba) ? std::move(ba_as_tgba) : std::move(tgba), std::move(ba)};
}

Automaton translate_to_tgba(const FormulaPtr& f, const TranslateOptions& options) {
  if (!options.reduce) return tableau(f, options).tgba;
  return translate(f, options).tgba;
}

Automaton degeneralize(const Automaton& tgba) {
  FERRY_CHECK(!tgba.state_based_acceptance);
  const int n = tgba.num_acceptance_sets;
  Automaton ba;
  ba.propositions = tgba.propositions;
  ba.name = tgba.name;
  ba.state_based_acceptance = true;
  ba.num_acceptance_sets = 1;
  if (tgba.num_states() == 0) {
    ba.out.emplace_back();
    ba.accepting.push_back(false);
    return ba;
  }
  const SccDecomposition scc = strongly_connected_components(tgba);
  const std::vector<bool> accepting_scc = accepting_components(tgba, scc);
  const std::uint32_t all_marks =
      n == 0 ? 0 : static_cast<std::uint32_t>((std::uint64_t{1} << n) - 1);
  // In a component whose internal edges all carry every mark, each state can start accepting.
  std::vector<bool> fully_marked(static_cast<size_t>(scc.count), true);
  for (int s = 0; s < tgba.num_states(); ++s) {
    if (scc.component[s] < 0) continue;
    for (const Transition& e : tgba.out[s])
      if (scc.component[e.target] == scc.component[s] && (e.marks & all_marks) != all_marks)
        fully_marked[scc.component[s]] = false;
  }
  // Level n means "all sets seen": the accepting copy. From level n counting restarts at 0.
  auto advance = [&](int level, std::uint32_t marks) {
    if (level == n) level = 0;
    while (level < n && (marks >> level & 1U)) ++level;
    return level;
  };
  // Any level is sound where a run starts or enters a component (the count only has to go
  // around each cycle), so entries pick the accepting copy n when the construction needs that
  // copy anyway: a first pass starting every entry at 0 finds which copies (q, n) exist.
  std::vector<bool> enter_at_top(static_cast<size_t>(tgba.num_states()), false);
  for (int s = 0; s < tgba.num_states(); ++s)
    enter_at_top[s] = scc.component[s] >= 0 && fully_marked[scc.component[s]] &&
                      accepting_scc[scc.component[s]];
  auto build = [&]() {
    Automaton result = ba;
    std::map<std::pair<int, int>, int> state_of;
    std::deque<std::pair<int, int>> to_expand;
    auto state_for = [&](int q, int level) {
      auto [it, inserted] = state_of.emplace(std::make_pair(q, level), result.num_states());
      if (inserted) {
        result.out.emplace_back();
        result.accepting.push_back(level == n);
        to_expand.emplace_back(q, level);
      }
      return it->second;
    };
    auto entry_level = [&](int q) { return enter_at_top[q] ? n : 0; };
    result.initial_state = state_for(tgba.initial_state, entry_level(tgba.initial_state));
    while (!to_expand.empty()) {
      const auto [q, level] = to_expand.front();
      to_expand.pop_front();
      const int source = state_of.at({q, level});
      for (const Transition& e : tgba.out[q]) {
        int next_level;
        if (scc.component[e.target] != scc.component[q]) {
          next_level = entry_level(e.target);  // a new component: the count starts over
        } else if (!accepting_scc[scc.component[q]]) {
          next_level = 0;  // no accepting cycle here: counting is pointless
        } else {
          next_level = advance(level, e.marks);
        }
        const int target = state_for(e.target, next_level);
        result.out[source].push_back(Transition{target, e.guard, 0});
      }
    }
    return std::make_pair(result, state_of);
  };
  auto [first, first_states] = build();
  bool changed = false;
  for (int q = 0; q < tgba.num_states(); ++q) {
    if (!enter_at_top[q] && first_states.count({q, n})) {
      enter_at_top[q] = true;
      changed = true;
    }
  }
  if (!changed) return first;
  return build().first;
}

Automaton translate_to_ba(const FormulaPtr& f, const TranslateOptions& options) {
  return ba_of(tableau(f, options), options);
}

}  // namespace ferry::ltl
