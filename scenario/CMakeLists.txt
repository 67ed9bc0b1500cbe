# ferry::scenario: the YAML scenario (docs/scenario.md), its validation, rounds, and the trajectory
# exchange format (docs/formats.md). yaml-cpp and nlohmann_json stay private.
ferry_add_module(scenario
  SOURCES
    scenario.cc
    plan_actions.cc
    self_contact.cc
    cooperative_grasp.cc
    derived_configurations.cc
    trajectory.cc
    internal/yaml_reader.cc
    internal/round_json.cc
  PUBLIC_DEPS
    ferry::geometry
  PRIVATE_DEPS
    yaml-cpp
    nlohmann_json::nlohmann_json
)
