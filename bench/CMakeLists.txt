# Google Benchmark programs, one per module: speed and memory targets live here, never in tests.
ferry_add_bench(ltl_plan_bench SOURCES ltl_plan_bench.cc LIBS ferry::ltl)
ferry_add_bench(dynamics_bench SOURCES dynamics_bench.cc LIBS ferry::dynamics)
ferry_add_bench(verify_bench SOURCES verify_bench.cc LIBS ferry::verify ferry::scenario)
ferry_add_bench(geometry_bench SOURCES geometry_bench.cc LIBS ferry::geometry)
if(FERRY_WITH_RENDERING)
  ferry_add_bench(viz_bench SOURCES viz_bench.cc LIBS ferry::viz ferry::scenario)
endif()
ferry_add_bench(navfn_bench SOURCES navfn_bench.cc LIBS ferry::navfn ferry::scenario)
ferry_add_bench(ltl_translate_bench SOURCES ltl_translate_bench.cc LIBS ferry::ltl)
# Not a Google Benchmark: sizes against a reference translator's, over a corpus (see the file).
add_executable(ltl_size_table ltl_size_table.cc)
target_link_libraries(ltl_size_table PRIVATE ferry::ltl)
ferry_set_warnings(ltl_size_table)
