# Tests of navfn/ (ferry_add_test).
ferry_add_test(point_world_test SOURCES point_world_test.cc LIBS ferry::navfn ferry::geometry)
ferry_add_test(navigation_function_test SOURCES navigation_function_test.cc LIBS ferry::navfn ferry::scenario)
ferry_add_test(round_executor_test SOURCES round_executor_test.cc LIBS ferry::navfn ferry::scenario ferry::dynamics ferry::verify)
ferry_add_test(controller_test SOURCES controller_test.cc LIBS ferry::navfn)

# The generated round family (docs/control.md): the generator, the measurement tool that runs all of
# it (not part of the suite), and the suite's two end-to-end cases.
add_library(ferry_round_family STATIC round_family.cc)
target_include_directories(ferry_round_family PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(ferry_round_family PUBLIC ferry::common)
ferry_set_warnings(ferry_round_family)
add_executable(round_family round_family_main.cc)
target_link_libraries(round_family PRIVATE ferry_round_family ferry::navfn ferry::scenario ferry::verify)
target_compile_definitions(round_family PRIVATE FERRY_ASSETS_DIR="${FERRY_ASSETS_DIR}")
ferry_set_warnings(round_family)
ferry_add_test(round_family_test SOURCES round_family_test.cc
               LIBS ferry_round_family ferry::navfn ferry::scenario ferry::verify)
ferry_add_test(cooperative_navigation_test SOURCES cooperative_navigation_test.cc LIBS ferry::navfn ferry::scenario)
ferry_add_test(cooperative_round_test SOURCES cooperative_round_test.cc
               LIBS ferry::navfn ferry::scenario ferry::dynamics ferry::verify)
