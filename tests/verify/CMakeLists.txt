# Tests of verify/ (ferry_add_test).
ferry_add_test(verifier_test SOURCES verifier_test.cc LIBS ferry::verify ferry::scenario ferry::geometry ferry::common nlohmann_json::nlohmann_json)
ferry_add_test(body_model_test SOURCES body_model_test.cc LIBS ferry::verify ferry::scenario ferry::geometry)
ferry_add_test(urdf_model_test SOURCES urdf_model_test.cc LIBS ferry::verify ferry::geometry)
# Uses the plant to check the verifier's bound; only this test links ferry::dynamics.
ferry_add_test(acceleration_bound_test SOURCES acceleration_bound_test.cc LIBS ferry::verify ferry::dynamics ferry::scenario)
