# Tests of dynamics/ (ferry_add_test).
