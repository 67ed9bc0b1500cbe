#include "ltl/automata/guard_algebra.h"

#include <algorithm>

namespace ferry::ltl {
namespace {

// Does every valuation matching `context` match some cube of `guard`? Shannon expansion on a
// proposition the remaining cubes mention but `context` does not fix.
bool cube_implies_guard(const Cube& context, const std::vector<Cube>& guard) {
  std::vector<Cube> relevant;
  for (const Cube& cube : guard) {
    if ((cube.positive & context.negative) || (cube.negative & context.positive)) continue;
    Cube rest{cube.positive & ~context.positive, cube.negative & ~context.negative};
    if (rest.positive == 0 && rest.negative == 0) return true;  // context implies this cube
    relevant.push_back(rest);
  }
  if (relevant.empty()) return false;
  const PropSet mentioned = relevant[0].positive | relevant[0].negative;
  const PropSet bit = mentioned & (~mentioned + 1);  // lowest proposition of the first cube
  Cube with = context, without = context;
  with.positive |= bit;
  without.negative |= bit;
  return cube_implies_guard(with, relevant) && cube_implies_guard(without, relevant);
}

bool cube_order(const Cube& a, const Cube& b) {
  if (a.positive != b.positive) return a.positive < b.positive;
  return a.negative < b.negative;
}

}  // namespace

std::optional<Cube> conjoin(const Cube& a, const Cube& b) {
  Cube c{a.positive | b.positive, a.negative | b.negative};
  if (c.positive & c.negative) return std::nullopt;
  return c;
}

Guard conjoin(const Guard& a, const Guard& b) {
  Guard result;
  for (const Cube& x : a.cubes)
    for (const Cube& y : b.cubes)
      if (auto c = conjoin(x, y)) result.cubes.push_back(*c);
  return simplify_guard(std::move(result));
}

Guard disjoin(const Guard& a, const Guard& b) {
  Guard result = a;
  result.cubes.insert(result.cubes.end(), b.cubes.begin(), b.cubes.end());
  return simplify_guard(std::move(result));
}

Guard negate(const Guard& guard) {
  Guard result = Guard::always();
  for (const Cube& cube : guard.cubes) {
    Guard not_cube;  // !(l1 & l2 & …) = !l1 | !l2 | …
    for (int p = 0; p < kMaxPropositions; ++p) {
      const PropSet bit = PropSet{1} << p;
      if (cube.positive & bit) not_cube.cubes.push_back(Cube{0, bit});
      if (cube.negative & bit) not_cube.cubes.push_back(Cube{bit, 0});
    }
    result = conjoin(result, not_cube);
  }
  return result;
}

Guard subtract(const Guard& a, const Guard& b) {
  std::vector<Cube> pieces = a.cubes;
  for (const Cube& removed : b.cubes) {
    std::vector<Cube> outside;
    for (const Cube& piece : pieces) {
      if (!conjoin(piece, removed)) {  // disjoint already
        outside.push_back(piece);
        continue;
      }
      // piece & !(l1 & l2 & …) = piece & !l1 | piece & l1 & !l2 | …, over the literals of `removed`
      // that piece does not fix (it fixes none against them: they intersect).
      Cube prefix = piece;
      for (int p = 0; p < kMaxPropositions; ++p) {
        const PropSet bit = PropSet{1} << p;
        const bool positive = removed.positive & bit, negative = removed.negative & bit;
        if ((!positive && !negative) || ((prefix.positive | prefix.negative) & bit)) continue;
        Cube opposite = prefix;
        (positive ? opposite.negative : opposite.positive) |= bit;
        outside.push_back(opposite);
        (positive ? prefix.positive : prefix.negative) |= bit;
      }
    }
    pieces = std::move(outside);
  }
  return simplify_guard(Guard{std::move(pieces)});
}

bool implies(const Guard& a, const Guard& b) {
  for (const Cube& cube : a.cubes)
    if (!cube_implies_guard(cube, b.cubes)) return false;
  return true;
}

bool equivalent(const Guard& a, const Guard& b) { return implies(a, b) && implies(b, a); }

bool intersects(const Guard& a, const Guard& b) {
  for (const Cube& x : a.cubes)
    for (const Cube& y : b.cubes)
      if (conjoin(x, y)) return true;
  return false;
}

Guard simplify_guard(Guard guard) {
  std::vector<Cube>& cubes = guard.cubes;
  bool changed = true;
  while (changed) {
    changed = false;
    // Drop cubes implied by another cube (keep the first of equal ones).
    std::vector<Cube> kept;
    for (size_t i = 0; i < cubes.size(); ++i) {
      bool subsumed = false;
      for (size_t j = 0; j < cubes.size() && !subsumed; ++j) {
        if (i == j || !cube_implies(cubes[i], cubes[j])) continue;
        subsumed = !(cubes[i] == cubes[j]) || j < i;
      }
      if (!subsumed) kept.push_back(cubes[i]);
    }
    changed = kept.size() != cubes.size();
    cubes = std::move(kept);
    // Merge cubes equal except for the sign of one proposition, as many pairs per pass as meet
    // (restarting after each merge made minterm lists cubic).
    std::vector<bool> merged_away(cubes.size(), false);
    for (size_t i = 0; i < cubes.size(); ++i) {
      for (size_t j = i + 1; j < cubes.size() && !merged_away[i]; ++j) {
        if (merged_away[j]) continue;
        const PropSet flipped = cubes[i].positive ^ cubes[j].positive;
        if (flipped == 0 || (flipped & (flipped - 1)) != 0) continue;  // exactly one proposition
        if ((cubes[i].negative ^ cubes[j].negative) != flipped) continue;
        if ((cubes[i].positive | cubes[i].negative) != (cubes[j].positive | cubes[j].negative))
          continue;
        cubes[i].positive &= ~flipped;
        cubes[i].negative &= ~flipped;
        merged_away[j] = true;
        changed = true;
      }
    }
    std::vector<Cube> remaining;
    for (size_t i = 0; i < cubes.size(); ++i)
      if (!merged_away[i]) remaining.push_back(cubes[i]);
    cubes = std::move(remaining);
  }
  std::sort(cubes.begin(), cubes.end(), cube_order);
  return guard;
}

}  // namespace ferry::ltl
