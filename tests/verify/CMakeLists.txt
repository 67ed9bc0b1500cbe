# Tests of verify/ (ferry_add_test).
ferry_add_test(verifier_test SOURCES verifier_test.cc LIBS ferry::verify ferry::scenario ferry::geometry ferry::common nlohmann_json::nlohmann_json)
ferry_add_test(body_model_test SOURCES body_model_test.cc LIBS ferry::verify ferry::scenario ferry::geometry)
ferry_add_test(urdf_model_test SOURCES urdf_model_test.cc LIBS ferry::verify ferry::geometry)
# Tests may use the plant and the simulator (dynamics/, navfn/); the verifier library does not.
# The acceleration bound against Bullet and eq. (1), free, holding and in a closed chain: 1.4 s CPU.
ferry_add_test(acceleration_bound_test SOURCES acceleration_bound_test.cc LIBS ferry::verify ferry::dynamics ferry::scenario)
# The planted-fault suite simulates both bundled scenarios (navfn, 2 ms sampling) once per test process
# and verifies 16 faulty copies: 1.9 s + 4.6 s of CPU time for its two tests (measured, load ~6).
ferry_add_test(planted_test SOURCES planted/planted_test.cc LIBS ferry::verify ferry::navfn ferry::scenario ferry::common)
# FCL's gap near a threshold against geometry/'s certified gap (300 pairs, well under a second).
ferry_add_test(fcl_distance_test SOURCES fcl_distance_test.cc LIBS ferry::verify ferry::geometry)
# Cooperative groups (issue 19): synthetic trajectories of two holders and a bar, 11 verifications (2.6 s CPU).
ferry_add_test(cooperative_test SOURCES cooperative_test.cc LIBS ferry::verify ferry::scenario ferry::geometry)
