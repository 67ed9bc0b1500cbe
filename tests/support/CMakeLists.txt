# Helpers shared by every test program (linked by ferry_add_test).
add_library(ferry_test_support STATIC scratch_folder.cc)
target_include_directories(ferry_test_support PUBLIC "${PROJECT_SOURCE_DIR}/tests")
target_link_libraries(ferry_test_support PUBLIC GTest::gtest)
ferry_set_warnings(ferry_test_support)
