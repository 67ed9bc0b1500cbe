// Any text as the DOT file of `ferry render --figure fig3 --dot FILE` (viz/ts_graph.h): read as Fig. 3
// reads it (Graphviz's parser, the size bounds, the styling) or rejected with an InputError. The layout
// is left out: it is Graphviz's own code, runs only on graphs within the bounds, and takes seconds.
#include <cstdint>
#include <string>

#include "common/errors.h"
#include "viz/ts_graph.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const ferry::viz::TsGraphSummary summary =
        ferry::viz::read_transition_system_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.dot", "");
    FERRY_CHECK(summary.states <= ferry::viz::kMaxDrawnStates);
    FERRY_CHECK(summary.transitions + summary.self_loops <= ferry::viz::kMaxDrawnEdges);
    FERRY_CHECK(summary.unreachable_states >= 0 && summary.prefix_states >= 0 && summary.cycle_states >= 0);
  } catch (const ferry::InputError&) {
  }
  return 0;
}
