# Tests of verify/ (ferry_add_test).
