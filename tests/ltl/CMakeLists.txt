# Tests of ltl/ (ferry_add_test).
