# Tests of viz/ (ferry_add_test).
