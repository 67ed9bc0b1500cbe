# The `ferry` program. Each subcommand is one apps/cmd_*.cc registering itself (command_registry.h).
# The subcommands and the command line form an object library, so that tests/apps/command_line_test
# links the same parser; a static library would drop the registrations, which nothing references by
# name.
add_library(ferry_commands OBJECT command_line.cc command_registry.cc guarded_main.cc option_checks.cc)
target_include_directories(ferry_commands PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(ferry_commands PUBLIC ferry::common CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(ferry_commands PRIVATE FERRY_VERSION="${PROJECT_VERSION}")
ferry_set_warnings(ferry_commands)

add_executable(ferry main.cc)
target_link_libraries(ferry PRIVATE ferry_commands)
ferry_set_warnings(ferry)

# Subcommands (one line each: sources, then the modules they use).
target_sources(ferry_commands PRIVATE cmd_check.cc)
target_link_libraries(ferry_commands PUBLIC ferry::scenario ferry::ltl)
target_sources(ferry_commands PRIVATE cmd_ltl.cc)
target_link_libraries(ferry_commands PUBLIC ferry::ltl)
target_sources(ferry_commands PRIVATE cmd_query.cc)
target_link_libraries(ferry_commands PUBLIC ferry::geometry)
target_sources(ferry_commands PRIVATE cmd_fit.cc)
target_link_libraries(ferry_commands PUBLIC ferry::geometry)
target_sources(ferry_commands PRIVATE cmd_simulate.cc)
target_link_libraries(ferry_commands PUBLIC ferry::navfn ferry::scenario)
if(FERRY_WITH_RENDERING)
  target_sources(ferry_commands PRIVATE cmd_render.cc)
  target_link_libraries(ferry_commands PUBLIC ferry::viz ferry::scenario)
endif()
target_sources(ferry_commands PRIVATE cmd_verify.cc)
target_link_libraries(ferry_commands PUBLIC ferry::verify ferry::scenario ferry::ltl)
target_sources(ferry_commands PRIVATE cmd_plan.cc)
target_link_libraries(ferry_commands PUBLIC ferry::ltl ferry::scenario ferry::pipeline)
target_sources(ferry_commands PRIVATE cmd_run.cc cmd_demo.cc run_figures.cc)
target_link_libraries(ferry_commands PUBLIC ferry::pipeline)
if(FERRY_WITH_RENDERING)
  target_compile_definitions(ferry_commands PRIVATE FERRY_WITH_RENDERING)
endif()
target_compile_definitions(ferry_commands PRIVATE FERRY_ASSETS_DIR="${FERRY_ASSETS_DIR}")
