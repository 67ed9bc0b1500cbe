# End-to-end tests of the `ferry` program (run as a subprocess).
foreach(test bad_inputs_test run_test plan_test single_file_outputs_test two_programs_test)
  ferry_add_test(${test} SOURCES ${test}.cc support.cc LIBS nlohmann_json::nlohmann_json TIMEOUT 900)
  target_compile_definitions(${test} PRIVATE FERRY_BINARY="$<TARGET_FILE:ferry>")
  add_dependencies(${test} ferry ferry-full)
  if(FERRY_WITH_RENDERING)
    target_compile_definitions(${test} PRIVATE FERRY_WITH_RENDERING)
  endif()
endforeach()

# The error boundary of main(), tested in-process.
ferry_add_test(guarded_main_test SOURCES guarded_main_test.cc ${PROJECT_SOURCE_DIR}/apps/guarded_main.cc LIBS ferry::common)
target_include_directories(guarded_main_test PRIVATE "${PROJECT_SOURCE_DIR}")

# The command-line parser with every subcommand (those of `ferry-full`), tested in-process (the
# subcommands are not run).
ferry_add_test(command_line_test SOURCES command_line_test.cc LIBS ferry_commands ferry_full_program_commands)
