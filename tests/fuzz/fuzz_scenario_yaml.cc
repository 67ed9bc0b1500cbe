// Any text as a scenario file in assets/scenarios/ (so that ../models/… resolves): loaded or
// rejected with an InputError.
#include <cstdint>
#include <string>

#include "common/errors.h"
#include "scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    ferry::scenario::load_scenario_text(std::string(reinterpret_cast<const char*>(data), size),
                                        std::string(FERRY_ASSETS_DIR) + "/scenarios/fuzz.yaml");
  } catch (const ferry::InputError&) {
  }
  return 0;
}
