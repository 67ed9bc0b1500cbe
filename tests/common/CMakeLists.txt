# Tests of common/ (ferry_add_test).
ferry_add_test(atomic_file_test SOURCES atomic_file_test.cc LIBS ferry::common)
ferry_add_test(output_ownership_test SOURCES output_ownership_test.cc LIBS ferry::common)
ferry_add_test(output_folder_test SOURCES output_folder_test.cc LIBS ferry::common nlohmann_json::nlohmann_json)
ferry_add_test(read_file_test SOURCES read_file_test.cc LIBS ferry::common)
ferry_add_test(echoed_test SOURCES echoed_test.cc LIBS ferry::common nlohmann_json::nlohmann_json)
ferry_add_test(discrete_test SOURCES discrete_test.cc LIBS ferry::common)
ferry_add_test(progress_test SOURCES progress_test.cc LIBS ferry::common)
ferry_add_test(yaml_reader_test SOURCES yaml_reader_test.cc LIBS ferry::common_yaml)
