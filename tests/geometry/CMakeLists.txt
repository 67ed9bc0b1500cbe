# Tests of geometry/ (ferry_add_test).
