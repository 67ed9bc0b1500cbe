# Tests of common/ (ferry_add_test).
ferry_add_test(atomic_file_test SOURCES atomic_file_test.cc LIBS ferry::common)
