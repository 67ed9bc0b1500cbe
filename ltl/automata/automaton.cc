#include "ltl/automata/automaton.h"

namespace ferry::ltl {

std::string guard_text(const Guard& guard, const std::vector<std::string>& propositions) {
  if (guard.cubes.empty()) return "false";
  std::string text;
  for (size_t c = 0; c < guard.cubes.size(); ++c) {
    const Cube& cube = guard.cubes[c];
    if (c > 0) text += " | ";
    if (cube.positive == 0 && cube.negative == 0) return "true";
    bool first = true;
    for (size_t p = 0; p < propositions.size(); ++p) {
      const PropSet bit = PropSet{1} << p;
      if (!((cube.positive | cube.negative) & bit)) continue;
      if (!first) text += " & ";
      if (cube.negative & bit) text += "!";
      text += propositions[p];
      first = false;
    }
  }
  return text;
}

}  // namespace ferry::ltl
