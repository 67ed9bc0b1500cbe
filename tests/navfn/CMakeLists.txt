# Tests of navfn/ (ferry_add_test).
ferry_add_test(point_world_test SOURCES point_world_test.cc LIBS ferry::navfn ferry::geometry)
