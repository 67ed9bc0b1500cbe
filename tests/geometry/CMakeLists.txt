# Tests of geometry/ (ferry_add_test).
ferry_add_test(point_queries_test SOURCES point_queries_test.cc LIBS ferry::geometry)
ferry_add_test(region_queries_test SOURCES region_queries_test.cc LIBS ferry::geometry)
ferry_add_test(pair_queries_test SOURCES pair_queries_test.cc LIBS ferry::geometry)
ferry_add_test(kinematic_chain_test SOURCES kinematic_chain_test.cc LIBS ferry::geometry)
ferry_add_test(pair_property_test SOURCES pair_property_test.cc LIBS ferry::geometry)
ferry_add_test(fit_test SOURCES fit_test.cc LIBS ferry::geometry)
ferry_add_test(pair_query_io_test SOURCES pair_query_io_test.cc LIBS ferry::geometry)
