ferry_add_module(common SOURCES errors.cc echoed.cc atomic_file.cc action_type.cc)
