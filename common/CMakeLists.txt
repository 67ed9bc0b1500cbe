ferry_add_module(common SOURCES errors.cc atomic_file.cc)
