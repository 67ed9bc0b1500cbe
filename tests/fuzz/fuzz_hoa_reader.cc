// Any text: the HOA reader accepts or rejects with an InputError, and what it accepts writes back
// to HOA that reads to an automaton of the same size.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "common/errors.h"
#include "ltl/automata/hoa.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const ferry::ltl::Automaton automaton = ferry::ltl::read_hoa(text, "fuzz.hoa");
    const ferry::ltl::Automaton again = ferry::ltl::read_hoa(ferry::ltl::write_hoa(automaton), "again.hoa");
    if (again.num_states() != automaton.num_states() || again.num_edges() != automaton.num_edges()) std::abort();
  } catch (const ferry::InputError&) {
  }
  return 0;
}
