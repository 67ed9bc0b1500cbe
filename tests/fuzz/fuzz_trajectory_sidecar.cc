// Any text as the sidecar (trajectory.csv.json) of a trajectory of the Fig. 3-4 scenario: read or
// rejected with an InputError. Accepted rounds must apply one after the other from the initial state.
#include <cstdint>
#include <string>

#include "common/errors.h"
#include "scenario/trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ferry::scenario::Scenario scenario =
      ferry::scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_ltl.yaml");
  ferry::scenario::Trajectory trajectory;
  try {
    ferry::scenario::parse_trajectory_sidecar(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv.json",
                                              scenario, trajectory);
    ferry::scenario::DiscreteState state = scenario.initial_state();
    for (const ferry::scenario::RoundRecord& record : trajectory.rounds) {
      FERRY_CHECK(ferry::scenario::check_round(scenario, state, record.actions).empty());
      state = scenario.apply(state, record.actions);
    }
  } catch (const ferry::InputError&) {
  }
  return 0;
}
