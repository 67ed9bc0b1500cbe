# libFuzzer targets for every input Ferry reads (built with FERRY_BUILD_FUZZ=ON and clang, see the
# `asan` preset). Each has a seed corpus in tests/fuzz/corpus/<target>/; scripts/fuzz.sh runs them
# for a bounded, seeded time. Crashes found become regression inputs in tests/fuzz/regressions/.
function(ferry_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE FERRY_ASSETS_DIR="${FERRY_ASSETS_DIR}")
  ferry_set_warnings(${name})
endfunction()

ferry_add_fuzzer(fuzz_ltl_parser SOURCES fuzz_ltl_parser.cc LIBS ferry::ltl)
ferry_add_fuzzer(fuzz_hoa_reader SOURCES fuzz_hoa_reader.cc LIBS ferry::ltl)
ferry_add_fuzzer(fuzz_trajectory_csv SOURCES fuzz_trajectory_csv.cc LIBS ferry::scenario)
ferry_add_fuzzer(fuzz_scenario_yaml SOURCES fuzz_scenario_yaml.cc LIBS ferry::scenario)
ferry_add_fuzzer(fuzz_query_json SOURCES fuzz_query_json.cc LIBS ferry::geometry)
ferry_add_fuzzer(fuzz_model_files SOURCES fuzz_model_files.cc LIBS ferry::geometry)
ferry_add_fuzzer(fuzz_plan_json SOURCES fuzz_plan_json.cc LIBS ferry::ltl)
ferry_add_fuzzer(fuzz_trajectory_sidecar SOURCES fuzz_trajectory_sidecar.cc LIBS ferry::scenario)
# The front program's command line (its commands' options and checks, not their actions).
ferry_add_fuzzer(fuzz_command_line SOURCES fuzz_command_line.cc LIBS ferry_commands)
# The DOT file of `ferry render --dot` (viz/ts_graph.cc, with the mark it puts in what it writes,
# viz/internal/signature.cc). Only those sources of viz/ are compiled in, so that the sanitizer build
# does not build the renderer, OpenCV and EGL code for it.
if(FERRY_WITH_RENDERING)
  ferry_add_fuzzer(fuzz_dot_graph SOURCES fuzz_dot_graph.cc ${PROJECT_SOURCE_DIR}/viz/ts_graph.cc
                   ${PROJECT_SOURCE_DIR}/viz/internal/signature.cc LIBS ferry::ltl PkgConfig::GVC)
endif()
