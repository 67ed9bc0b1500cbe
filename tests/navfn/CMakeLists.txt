# Tests of navfn/ (ferry_add_test).
