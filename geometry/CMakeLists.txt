# Module geometry: library target ferry::geometry (see ferry_add_module in cmake/FerryModule.cmake).
