# Tests of scenario/ (ferry_add_test).
