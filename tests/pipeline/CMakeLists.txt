# Tests of pipeline/ (ferry_add_test), in-process: it links no rendering.
ferry_add_test(pipeline_test SOURCES pipeline_test.cc LIBS ferry::pipeline nlohmann_json::nlohmann_json)
