# Tests of apps/ (ferry_add_test).
