# Module verify: library target ferry::verify (see ferry_add_module in cmake/FerryModule.cmake).
