# Module ltl: library target ferry::ltl (see ferry_add_module in cmake/FerryModule.cmake).
