# Tests of common/ (ferry_add_test).
ferry_add_test(atomic_file_test SOURCES atomic_file_test.cc LIBS ferry::common)
ferry_add_test(read_file_test SOURCES read_file_test.cc LIBS ferry::common)
