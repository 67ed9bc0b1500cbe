#include "lasso_evaluator.h"

#include <stdexcept>
#include <unordered_map>

namespace ferry::ltl::testing {
namespace {

class Evaluator {
 public:
  explicit Evaluator(const Lasso& word) : word_(word) {
    if (word.cycle.empty()) throw std::invalid_argument("lasso with an empty cycle");
    length_ = static_cast<int>(word.prefix.size() + word.cycle.size());
  }

  // truth[i]: the formula holds at position i (positions beyond the first cycle repeat it).
  std::vector<bool> truth(const FormulaPtr& f) {
    auto found = memo_.find(f.get());
    if (found != memo_.end()) return found->second;
    std::vector<bool> value = compute(*f);
    memo_.emplace(f.get(), value);
    return value;
  }

 private:
  int successor(int i) const {
    return i + 1 < length_ ? i + 1 : static_cast<int>(word_.prefix.size());
  }
  const Letter& letter(int i) const {
    const int p = static_cast<int>(word_.prefix.size());
    return i < p ? word_.prefix[i] : word_.cycle[i - p];
  }

  // The fixpoint of v[i] = now[i] || (keep[i] && v[succ(i)])  (disjunctive = true) or
  // v[i] = now[i] && (keep[i] || v[succ(i)])  (disjunctive = false), least if `least`.
  std::vector<bool> fixpoint(const std::vector<bool>& now, const std::vector<bool>& keep,
                             bool disjunctive, bool least) {
    std::vector<bool> v(length_, !least);
    bool changed = true;
    while (changed) {
      changed = false;
      for (int i = length_ - 1; i >= 0; --i) {
        const bool next = v[successor(i)];
        const bool value = disjunctive ? (now[i] || (keep[i] && next)) : (now[i] && (keep[i] || next));
        if (value != v[i]) {
          v[i] = value;
          changed = true;
        }
      }
    }
    return v;
  }

  std::vector<bool> compute(const Formula& f) {
    std::vector<bool> v(length_);
    const std::vector<bool> all(length_, true), none(length_, false);
    switch (f.op()) {
      case Op::kTrue: return all;
      case Op::kFalse: return none;
      case Op::kAtom:
        for (int i = 0; i < length_; ++i) v[i] = letter(i).count(f.name()) > 0;
        return v;
      case Op::kNot: {
        const auto a = truth(f.child(0));
        for (int i = 0; i < length_; ++i) v[i] = !a[i];
        return v;
      }
      case Op::kAnd:
      case Op::kOr: {
        const bool is_and = f.op() == Op::kAnd;
        v.assign(length_, is_and);
        for (const FormulaPtr& child : f.children()) {
          const auto a = truth(child);
          for (int i = 0; i < length_; ++i) v[i] = is_and ? (v[i] && a[i]) : (v[i] || a[i]);
        }
        return v;
      }
      case Op::kNext: {
        const auto a = truth(f.child(0));
        for (int i = 0; i < length_; ++i) v[i] = a[successor(i)];
        return v;
      }
      default: break;
    }
    const auto a = truth(f.child(0));
    switch (f.op()) {
      case Op::kFinally: return fixpoint(a, all, true, true);
      case Op::kGlobally: return fixpoint(a, none, false, false);
      default: break;
    }
    const auto b = truth(f.child(1));
    switch (f.op()) {
      case Op::kXor:
      case Op::kImplies:
      case Op::kEquiv:
        for (int i = 0; i < length_; ++i) {
          v[i] = f.op() == Op::kXor ? a[i] != b[i] : f.op() == Op::kEquiv ? a[i] == b[i] : !a[i] || b[i];
        }
        return v;
      case Op::kUntil: return fixpoint(b, a, true, true);           // b | (a & X(a U b)), least
      case Op::kWeakUntil: return fixpoint(b, a, true, false);      // same, greatest
      case Op::kRelease: return fixpoint(b, a, false, false);       // b & (a | X(a R b)), greatest
      case Op::kStrongRelease: return fixpoint(b, a, false, true);  // same, least
      default: throw std::logic_error("unknown operator");
    }
  }

  const Lasso& word_;
  int length_ = 0;
  std::unordered_map<const Formula*, std::vector<bool>> memo_;
};

std::string letter_text(const Letter& letter) {
  std::string text = "{";
  for (const std::string& p : letter) text += (text.size() > 1 ? "," : "") + p;
  return text + "}";
}

}  // namespace

bool satisfies(const Lasso& word, const FormulaPtr& f) { return Evaluator(word).truth(f)[0]; }

std::string to_string(const Lasso& word) {
  std::string text;
  for (const Letter& l : word.prefix) text += letter_text(l) + " ";
  text += "(";
  for (size_t i = 0; i < word.cycle.size(); ++i) text += (i ? " " : "") + letter_text(word.cycle[i]);
  return text + ")^w";
}

}  // namespace ferry::ltl::testing
