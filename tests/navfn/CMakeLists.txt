# Tests of navfn/ (ferry_add_test).
ferry_add_test(point_world_test SOURCES point_world_test.cc LIBS ferry::navfn ferry::geometry)
ferry_add_test(navigation_function_test SOURCES navigation_function_test.cc LIBS ferry::navfn ferry::scenario)
ferry_add_test(round_executor_test SOURCES round_executor_test.cc LIBS ferry::navfn ferry::scenario ferry::dynamics ferry::verify)
ferry_add_test(controller_test SOURCES controller_test.cc LIBS ferry::navfn)
