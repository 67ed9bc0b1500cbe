# Module viz: library target ferry::viz (see ferry_add_module in cmake/FerryModule.cmake).
