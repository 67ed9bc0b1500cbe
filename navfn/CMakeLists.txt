# Module navfn: library target ferry::navfn (see ferry_add_module in cmake/FerryModule.cmake).
