cmake_minimum_required(VERSION 3.25)
project(ferry VERSION 0.1.0 DESCRIPTION "Multi-agent motion planning and object transportation under LTL goals" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FERRY_WITH_RENDERING "Build viz/ (EGL, OpenGL, Graphviz) and the render commands" ON)
option(FERRY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FERRY_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FERRY_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(FERRY_WERROR "Treat warnings in Ferry's own code as errors (on in CI: scripts/test.sh)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(FerryDependencies)
include(FerryModule)

# The assets folder is read at run time (bundled scenarios, models, demo inputs) by apps/, tests/ and
# bench/ only, which define FERRY_ASSETS_DIR for themselves: the libraries know no source path.
set(FERRY_ASSETS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")

# Module order follows the dependency direction: common <- geometry <- scenario <- dynamics <- navfn;
# geometry <- verify; ltl depends on nothing physical; pipeline runs the loop over all of them but viz;
# viz reads results; apps wires everything.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(scenario)
add_subdirectory(ltl)
add_subdirectory(planning_bridge)
add_subdirectory(dynamics)
add_subdirectory(navfn)
add_subdirectory(verify)
add_subdirectory(pipeline)
if(FERRY_WITH_RENDERING)
  add_subdirectory(viz)
endif()
add_subdirectory(campaign)
add_subdirectory(apps)

if(FERRY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FERRY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
