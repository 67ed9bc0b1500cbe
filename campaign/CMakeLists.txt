# Module campaign: specs, generators, worker processes, resumable folders, reports (yaml-cpp, through
# ferry::common_yaml, the YAML reader, and nlohmann_json private; OpenCV private, for the plots, only
# with FERRY_WITH_RENDERING; MPI only when CMake's FindMPI found it). One source per line.
ferry_add_module(campaign
  SOURCES
    spec.cc
    results.cc
    worker.cc
    folder.cc
    execute.cc
    report.cc
    internal/generator.cc
  PUBLIC_DEPS
    ferry::common
  PRIVATE_DEPS
    ferry::scenario
    ferry::common_yaml
    nlohmann_json::nlohmann_json
)
if(FERRY_WITH_RENDERING)
  target_sources(ferry_campaign PRIVATE plot.cc)
  target_compile_definitions(ferry_campaign PRIVATE FERRY_WITH_RENDERING)
  target_link_libraries(ferry_campaign PRIVATE ferry::viz opencv_core opencv_imgproc)
endif()
if(FERRY_WITH_MPI)
  target_sources(ferry_campaign PRIVATE mpi.cc)
  target_link_libraries(ferry_campaign PRIVATE MPI::MPI_CXX)
endif()
