# The `ferry` program. Each subcommand is one apps/cmd_*.cc registering itself (command_registry.h).
# The subcommands and the command line form object libraries, so that tests/apps/command_line_test
# links the same parser; a static library would drop the registrations, which nothing references by
# name.
#
# Two executables (apps/full_program.h, docs/architecture.md "Two programs"): `ferry-full` has every
# command; the front program `ferry` has those of ferry_commands and starts `ferry-full` for the
# commands of ferry_full_program_commands (simulate, render, run, demo), so that the others start
# without loading the physics and rendering libraries.
add_library(ferry_commands OBJECT command_line.cc command_registry.cc full_program.cc guarded_main.cc option_checks.cc)
target_include_directories(ferry_commands PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(ferry_commands PUBLIC ferry::common CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(ferry_commands PRIVATE FERRY_VERSION="${PROJECT_VERSION}")
ferry_set_warnings(ferry_commands)
add_library(ferry_full_program_commands OBJECT)
# ferry_commands for its usage requirements (includes, CLI11, definitions); its objects are linked
# by each executable itself: object libraries do not pass their objects on.
target_link_libraries(ferry_full_program_commands PUBLIC ferry_commands)
ferry_set_warnings(ferry_full_program_commands)
if(FERRY_WITH_RENDERING)
  target_compile_definitions(ferry_commands PUBLIC FERRY_WITH_RENDERING)
endif()
# Never a unity build (the asan preset's CMAKE_UNITY_BUILD): every cmd_*.cc has its own file-local
# `registration` object, which one combined source would define twice.
set_target_properties(ferry_commands ferry_full_program_commands PROPERTIES UNITY_BUILD OFF)

add_executable(ferry main.cc forward_to_full_program.cc)
# --as-needed: ferry::dynamics, for check's payload rule (the gravity torques of rigid_body_terms, no
# Bullet call), names Bullet among its link dependencies, which the front program never calls.
target_link_libraries(ferry PRIVATE ferry_commands)
target_link_options(ferry PRIVATE "LINKER:--as-needed")
ferry_set_warnings(ferry)
add_executable(ferry-full main.cc)
target_link_libraries(ferry-full PRIVATE ferry_commands ferry_full_program_commands)
ferry_set_warnings(ferry-full)
# `ferry` execs `ferry-full` for the full program's commands: building one builds both.
add_dependencies(ferry ferry-full)

# Subcommands (one line each: sources, then the modules they use).
target_sources(ferry_commands PRIVATE cmd_check.cc)
target_link_libraries(ferry_commands PUBLIC ferry::scenario ferry::ltl ferry::planning_bridge ferry::dynamics)
target_sources(ferry_commands PRIVATE cmd_ltl.cc)
target_link_libraries(ferry_commands PUBLIC ferry::ltl)
target_sources(ferry_commands PRIVATE cmd_query.cc)
target_link_libraries(ferry_commands PUBLIC ferry::geometry)
target_sources(ferry_commands PRIVATE cmd_fit.cc)
target_link_libraries(ferry_commands PUBLIC ferry::geometry)
target_sources(ferry_full_program_commands PRIVATE cmd_simulate.cc)
target_link_libraries(ferry_full_program_commands PUBLIC ferry::navfn ferry::scenario)
if(FERRY_WITH_RENDERING)
  target_sources(ferry_full_program_commands PRIVATE cmd_render.cc)
  target_link_libraries(ferry_full_program_commands PUBLIC ferry::viz ferry::scenario)
endif()
target_sources(ferry_commands PRIVATE cmd_verify.cc)
target_link_libraries(ferry_commands PUBLIC ferry::verify ferry::scenario ferry::ltl)
target_sources(ferry_commands PRIVATE cmd_plan.cc)
target_link_libraries(ferry_commands PUBLIC ferry::ltl ferry::scenario ferry::planning_bridge)
target_sources(ferry_full_program_commands PRIVATE cmd_run.cc cmd_demo.cc run_figures.cc)
target_link_libraries(ferry_full_program_commands PUBLIC ferry::pipeline)
target_compile_definitions(ferry_full_program_commands PRIVATE FERRY_ASSETS_DIR="${FERRY_ASSETS_DIR}")
# `ferry campaign` runs the loop of `ferry run` in its workers, so it lives in the full program too.
target_sources(ferry_full_program_commands PRIVATE cmd_campaign.cc campaign_runner.cc)
target_link_libraries(ferry_full_program_commands PUBLIC ferry::campaign)
if(FERRY_WITH_MPI)
  target_compile_definitions(ferry_full_program_commands PRIVATE FERRY_WITH_MPI)
endif()
