# Helpers that give every Ferry target the same flags, include root and naming.

# Warnings for Ferry's own code only (never for third-party headers).
function(ferry_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           $<$<BOOL:${FERRY_WERROR}>:-Werror>)
  # In a unity build every .cc is #included into one file, and GCC then reports each class of a .cc
  # that uses that file's anonymous namespace, as it would in a header (-Wsubobject-linkage). Each
  # .cc is still its own unit of meaning: the warning says nothing about the code there.
  if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
  endif()
endfunction()

# ferry_add_module(NAME SOURCES a.cc b.cc PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Creates the library ferry_NAME with the alias ferry::NAME; headers are included as "NAME/x.h".
function(ferry_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(ferry_${name} STATIC ${M_SOURCES})
  add_library(ferry::${name} ALIAS ferry_${name})
  target_include_directories(ferry_${name} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(ferry_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  set_target_properties(ferry_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  ferry_set_warnings(ferry_${name})
endfunction()

# ferry_add_test(NAME SOURCES a_test.cc LIBS ferry::geometry ...)
# One gtest executable, discovered by ctest; tests run from the build tree with FERRY_ASSETS_DIR set.
function(ferry_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} ferry_test_support GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE FERRY_ASSETS_DIR="${FERRY_ASSETS_DIR}"
                                             FERRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             FERRY_BINARY_DIR="${PROJECT_BINARY_DIR}")
  ferry_set_warnings(${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
endfunction()

# ferry_add_bench(NAME SOURCES a_bench.cc LIBS ...)
function(ferry_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE FERRY_ASSETS_DIR="${FERRY_ASSETS_DIR}")
  ferry_set_warnings(${name})
endfunction()
