# Tests of ltl/ (ferry_add_test).
ferry_add_test(ltl_ts_counts_test SOURCES ts_counts_test.cc LIBS ferry::ltl)
ferry_add_test(ltl_ts_transitions_test SOURCES ts_transitions_test.cc LIBS ferry::ltl)
ferry_add_test(ltl_ts_cooperative_test SOURCES ts_cooperative_test.cc LIBS ferry::ltl)
ferry_add_test(ltl_planner_optimality_test SOURCES planner_optimality_test.cc LIBS ferry::ltl)
ferry_add_test(ltl_planner_automata_test SOURCES planner_automata_test.cc LIBS ferry::ltl)
# Independent oracles for the translator tests: lasso evaluator, product emptiness, spin/lbt runners.
add_library(ltl_test_oracles STATIC lasso_evaluator.cc omega_oracle.cc external_translators.cc random_formulas.cc
            size_corpus.cc)
target_link_libraries(ltl_test_oracles PUBLIC ferry::ltl)
ferry_set_warnings(ltl_test_oracles)
ferry_add_test(ltl_crosscheck_test SOURCES crosscheck_test.cc LIBS ltl_test_oracles)
ferry_add_test(ltl_plan_io_test SOURCES plan_io_test.cc LIBS ferry::ltl)
ferry_add_test(ltl_formula_test SOURCES formula_test.cc LIBS ltl_test_oracles)
ferry_add_test(ltl_rewrite_test SOURCES rewrite_test.cc LIBS ltl_test_oracles)
ferry_add_test(ltl_translate_test SOURCES translate_test.cc LIBS ltl_test_oracles)
ferry_add_test(ltl_hoa_test SOURCES hoa_test.cc LIBS ltl_test_oracles)
ferry_add_test(ltl_planning_budget_test SOURCES planning_budget_test.cc LIBS ferry::ltl)
# The generator of tests/ltl/data/random_formula_sizes.csv (see the file).
add_executable(ltl_random_corpus random_corpus.cc)
target_link_libraries(ltl_random_corpus PRIVATE ltl_test_oracles)
ferry_set_warnings(ltl_random_corpus)
# Sizes against a reference translator's over a corpus (see the file); size_corpus_test checks them.
add_executable(ltl_size_table size_table.cc)
target_link_libraries(ltl_size_table PRIVATE ltl_test_oracles)
ferry_set_warnings(ltl_size_table)
ferry_add_test(ltl_size_corpus_test SOURCES size_corpus_test.cc LIBS ltl_test_oracles)
