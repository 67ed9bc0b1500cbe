# One folder per module; each holds gtest files named <unit>_test.cc and a CMakeLists.txt that calls
# ferry_add_test(). The end-to-end tests of the `ferry` program live in tests/apps.
add_subdirectory(support)
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(scenario)
add_subdirectory(ltl)
add_subdirectory(dynamics)
add_subdirectory(navfn)
add_subdirectory(verify)
add_subdirectory(pipeline)
if(FERRY_WITH_RENDERING)
  add_subdirectory(viz)
endif()
add_subdirectory(apps)
add_subdirectory(campaign)
if(FERRY_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# The include graph follows the layering of docs/architecture.md.
add_test(NAME Layering.IncludeGraph COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.sh" "${PROJECT_SOURCE_DIR}")
