ferry_add_module(common SOURCES errors.cc echoed.cc atomic_file.cc read_file.cc discrete.cc round_status.cc input_files.cc output_folder.cc output_ownership.cc utc_time.cc progress.cc
                 PRIVATE_DEPS nlohmann_json::nlohmann_json)
