// Any text as a plan.json (ltl/plan_io.h): parsed or rejected with an InputError. An accepted plan's
// rounds are the projection of its states (the reader checks it); here they must also be as many as
// the states give.
#include <cstdint>
#include <string>

#include "common/errors.h"
#include "ltl/plan_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const ferry::ltl::PlanDocument doc =
        ferry::ltl::parse_plan_json(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    std::vector<ferry::Round> prefix, suffix;
    ferry::ltl::plan_rounds(doc.plan, prefix, suffix);
    FERRY_CHECK(prefix.size() == doc.prefix_rounds.size() && suffix.size() == doc.suffix_rounds.size());
  } catch (const ferry::InputError&) {
  }
  return 0;
}
