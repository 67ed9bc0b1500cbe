# One folder per module; each holds gtest files named <unit>_test.cc and a CMakeLists.txt that calls
# ferry_add_test(). The end-to-end tests of the `ferry` program live in tests/apps.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(scenario)
add_subdirectory(ltl)
add_subdirectory(dynamics)
add_subdirectory(navfn)
add_subdirectory(verify)
if(FERRY_WITH_RENDERING)
  add_subdirectory(viz)
endif()
add_subdirectory(apps)
