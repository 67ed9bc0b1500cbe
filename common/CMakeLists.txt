ferry_add_module(common SOURCES errors.cc echoed.cc atomic_file.cc read_file.cc discrete.cc round_status.cc input_files.cc output_folder.cc output_ownership.cc utc_time.cc progress.cc
                 PRIVATE_DEPS nlohmann_json::nlohmann_json)
# ferry::common_yaml: the one YAML reader (internal/yaml_reader.h) of scenario/ and campaign/. Its header
# exposes yaml-cpp, so yaml-cpp is public here and reaches only the modules that read YAML.
ferry_add_module(common_yaml SOURCES internal/yaml_reader.cc
                 PUBLIC_DEPS ferry::common yaml-cpp Eigen3::Eigen)
