// Any text as a trajectory of the Fig. 2 scenario: parsed or rejected with an InputError.
#include <cstdint>
#include <string>

#include "common/errors.h"
#include "scenario/trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ferry::scenario::Scenario scenario =
      ferry::scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_transitions.yaml");
  try {
    ferry::scenario::parse_trajectory_csv(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv", scenario);
  } catch (const ferry::InputError&) {
  }
  return 0;
}
