# Tests of common/ (ferry_add_test).
