#pragma once
// Boolean operations on the DNF guards of automaton.h: conjunction, semantic implication (by
// Shannon expansion on the propositions the guards mention, so it is exact for any number of
// propositions), and a cheap canonicalization that keeps guards short and printable.
#include <optional>

#include "ltl/automata/automaton.h"

namespace ferry::ltl {

/// The conjunction of two cubes, or nothing if they contradict each other.
std::optional<Cube> conjoin(const Cube& a, const Cube& b);
/// Every valuation matching `a` matches `b` (b's literals are a subset of a's).
inline bool cube_implies(const Cube& a, const Cube& b) {
  return (b.positive & ~a.positive) == 0 && (b.negative & ~a.negative) == 0;
}
Guard conjoin(const Guard& a, const Guard& b);
Guard disjoin(const Guard& a, const Guard& b);
/// The complement (De Morgan on the DNF, simplified).
Guard negate(const Guard& guard);
/// a & !b, cube by cube: a cube that contradicts a cube of b keeps it whole, one that overlaps it
/// is split into disjoint pieces outside it (cheaper and shorter than conjoin(a, negate(b))).
Guard subtract(const Guard& a, const Guard& b);
/// Exact: every valuation matching `a` matches `b`.
bool implies(const Guard& a, const Guard& b);
bool equivalent(const Guard& a, const Guard& b);
/// Some valuation matches both.
bool intersects(const Guard& a, const Guard& b);
/// An equivalent guard without cubes subsumed by other cubes and with cubes that differ in one
/// literal's sign merged (a & b | a & !b = a); cubes sorted, so equal inputs print alike.
Guard simplify_guard(Guard guard);

}  // namespace ferry::ltl
