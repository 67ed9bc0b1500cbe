// Any text: the parser never crashes, and what it accepts prints and re-parses to the same formula.
// Small formulas are also translated, so the translator sees fuzzed input too.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "ltl/automata/formula.h"
#include "ltl/automata/translate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const ferry::ltl::ParseResult parsed = ferry::ltl::parse_formula(text);
  if (!parsed.formula) return 0;
  const ferry::ltl::FormulaPtr& f = *parsed.formula;
  const ferry::ltl::ParseResult again = ferry::ltl::parse_formula(f->to_string());
  if (!again.formula || !ferry::ltl::equal(**again.formula, *f)) std::abort();  // printing must round-trip
  // Translation is exponential in the worst case: keep fuzzed formulas small enough for 1 s.
  if (f->size() <= 12 && ferry::ltl::atomic_propositions(f).size() <= 4) ferry::ltl::translate_to_ba(f);
  return 0;
}
