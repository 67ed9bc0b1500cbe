# ferry::scenario: the YAML scenario (docs/scenario.md), its validation, rounds, and the trajectory
# exchange format (docs/formats.md). yaml-cpp (through ferry::common_yaml, the YAML reader) and
# nlohmann_json stay private.
ferry_add_module(scenario
  SOURCES
    scenario.cc
    plan_actions.cc
    self_contact.cc
    cooperative_grasp.cc
    derived_configurations.cc
    trajectory.cc
    internal/round_json.cc
  PUBLIC_DEPS
    ferry::geometry
  PRIVATE_DEPS
    ferry::common_yaml
    nlohmann_json::nlohmann_json
)
