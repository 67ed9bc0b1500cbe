# Tests of verify/ (ferry_add_test).
ferry_add_test(verifier_test SOURCES verifier_test.cc LIBS ferry::verify ferry::scenario ferry::geometry ferry::common nlohmann_json::nlohmann_json)
ferry_add_test(body_model_test SOURCES body_model_test.cc LIBS ferry::verify ferry::scenario ferry::geometry)
ferry_add_test(urdf_model_test SOURCES urdf_model_test.cc LIBS ferry::verify ferry::geometry)
