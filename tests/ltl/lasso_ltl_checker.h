#pragma once
// An LTL evaluator on ultimately periodic words u v^ω, independent of the automata: the truth of
// every subformula at every lasso position by least (U, F, M) and greatest (R, G, W) fixpoints.
#include <functional>
#include <string>
#include <vector>

#include "ltl/automata/automaton.h"
#include "ltl/automata/formula.h"

namespace ferry::ltl::testing {

/// labels[i] = L(state i) of the lasso positions 0 … n−1; after position n−1 the word continues at
/// position loop_start. `propositions` gives the bit of each proposition name in a label.
inline bool holds_on_lasso(const FormulaPtr& f, const std::vector<PropSet>& labels, int loop_start,
                           const std::vector<std::string>& propositions) {
  const int n = static_cast<int>(labels.size());
  auto next = [&](int i) { return i + 1 < n ? i + 1 : loop_start; };
  std::function<std::vector<bool>(const FormulaPtr&)> eval = [&](const FormulaPtr& g) -> std::vector<bool> {
    std::vector<bool> value(n, false);
    switch (g->op()) {
      case Op::kTrue: value.assign(n, true); break;
      case Op::kFalse: break;
      case Op::kAtom: {
        int bit = -1;
        for (size_t p = 0; p < propositions.size(); ++p)
          if (propositions[p] == g->name()) bit = static_cast<int>(p);
        for (int i = 0; i < n; ++i) value[i] = bit >= 0 && (labels[i] >> bit & 1);
        break;
      }
      case Op::kNot: {
        const auto a = eval(g->child(0));
        for (int i = 0; i < n; ++i) value[i] = !a[i];
        break;
      }
      case Op::kAnd: case Op::kOr: {
        const bool is_and = g->op() == Op::kAnd;
        value.assign(n, is_and);
        for (const FormulaPtr& c : g->children()) {
          const auto a = eval(c);
          for (int i = 0; i < n; ++i) value[i] = is_and ? (value[i] && a[i]) : (value[i] || a[i]);
        }
        break;
      }
      case Op::kXor: case Op::kImplies: case Op::kEquiv: {
        const auto a = eval(g->child(0)), b = eval(g->child(1));
        for (int i = 0; i < n; ++i)
          value[i] = g->op() == Op::kXor ? a[i] != b[i] : g->op() == Op::kImplies ? (!a[i] || b[i]) : a[i] == b[i];
        break;
      }
      case Op::kNext: {
        const auto a = eval(g->child(0));
        for (int i = 0; i < n; ++i) value[i] = a[next(i)];
        break;
      }
      default: {
        // Binary temporal operators as fixpoints of value(i) = now(i) ∨ (keep(i) ∧ value(next(i)))
        // (least for U, F, M) or value(i) = stop(i) ∧ (release(i) ∨ value(next(i))) (greatest for R, G, W).
        std::vector<bool> left(n, true), right;
        const Op op = g->op();
        if (op == Op::kFinally) {
          right = eval(g->child(0));
        } else if (op == Op::kGlobally) {
          right = eval(g->child(0));
          left.assign(n, false);
        } else {
          left = eval(g->child(0));
          right = eval(g->child(1));
        }
        const bool least = op == Op::kFinally || op == Op::kUntil || op == Op::kStrongRelease;
        value.assign(n, !least);
        for (int round = 0; round <= n; ++round)
          for (int i = n - 1; i >= 0; --i) {
            const bool later = value[next(i)];
            switch (op) {
              case Op::kFinally: value[i] = right[i] || later; break;
              case Op::kUntil: value[i] = right[i] || (left[i] && later); break;
              case Op::kStrongRelease: value[i] = right[i] && (left[i] || later); break;  // a M b
              case Op::kGlobally: value[i] = right[i] && later; break;
              case Op::kRelease: value[i] = right[i] && (left[i] || later); break;       // a R b
              case Op::kWeakUntil: value[i] = right[i] || (left[i] && later); break;
              default: break;
            }
          }
        break;
      }
    }
    return value;
  };
  return eval(f)[0];
}

}  // namespace ferry::ltl::testing
