ferry_add_module(common SOURCES errors.cc atomic_file.cc read_file.cc action_type.cc)
