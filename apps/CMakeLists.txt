# The `ferry` program. Each subcommand is one apps/cmd_*.cc registering itself (command_registry.h).
add_executable(ferry main.cc command_registry.cc)
target_include_directories(ferry PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(ferry PRIVATE ferry::common CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(ferry PRIVATE FERRY_VERSION="${PROJECT_VERSION}")
ferry_set_warnings(ferry)

# Subcommands (one line each: sources, then the modules they use).
target_sources(ferry PRIVATE cmd_check.cc)
target_link_libraries(ferry PRIVATE ferry::scenario ferry::ltl)
target_sources(ferry PRIVATE cmd_ltl.cc)
target_link_libraries(ferry PRIVATE ferry::ltl)
target_sources(ferry PRIVATE cmd_query.cc)
target_link_libraries(ferry PRIVATE ferry::geometry)
target_sources(ferry PRIVATE cmd_simulate.cc)
target_link_libraries(ferry PRIVATE ferry::navfn ferry::scenario)
target_sources(ferry PRIVATE cmd_fit.cc)
target_link_libraries(ferry PRIVATE ferry::geometry)
