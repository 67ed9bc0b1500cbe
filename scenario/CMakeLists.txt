# Module scenario: library target ferry::scenario (see ferry_add_module in cmake/FerryModule.cmake).
