# Tests of scenario/ (ferry_add_test).
ferry_add_test(scenario_test SOURCES scenario_test.cc LIBS ferry::scenario)
ferry_add_test(cooperative_scenario_test SOURCES cooperative_scenario_test.cc LIBS ferry::scenario)
ferry_add_test(trajectory_test SOURCES trajectory_test.cc LIBS ferry::scenario)
ferry_add_test(derived_configurations_test SOURCES derived_configurations_test.cc LIBS ferry::scenario)
