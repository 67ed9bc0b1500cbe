# Tests of ltl/ (ferry_add_test).
ferry_add_test(ltl_ts_counts_test SOURCES ts_counts_test.cc LIBS ferry::ltl)
ferry_add_test(ltl_ts_transitions_test SOURCES ts_transitions_test.cc LIBS ferry::ltl)
ferry_add_test(ltl_planner_optimality_test SOURCES planner_optimality_test.cc LIBS ferry::ltl)
ferry_add_test(ltl_planner_automata_test SOURCES planner_automata_test.cc LIBS ferry::ltl)
