# Tests of common/ (ferry_add_test).
ferry_add_test(atomic_file_test SOURCES atomic_file_test.cc LIBS ferry::common)
ferry_add_test(echoed_test SOURCES echoed_test.cc LIBS ferry::common nlohmann_json::nlohmann_json)
