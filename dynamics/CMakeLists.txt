# Module dynamics: library target ferry::dynamics (see ferry_add_module in cmake/FerryModule.cmake).
