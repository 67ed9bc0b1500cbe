# Module verify: library target ferry::verify (see ferry_add_module in cmake/FerryModule.cmake).
# The referee of the controller: it must never link ferry::navfn or ferry::dynamics.
ferry_add_module(verify
  SOURCES
    verifier.cc
    report_json.cc
    internal/body_model.cc
    internal/checks.cc
    internal/fcl_distance.cc
    internal/interval_prover.cc
    internal/urdf_model.cc
    internal/acceleration_bound.cc
  PUBLIC_DEPS
    ferry::geometry
    ferry::scenario
    Eigen3::Eigen
  PRIVATE_DEPS
    ferry::common
    fcl
    nlohmann_json::nlohmann_json
    tinyxml2::tinyxml2
)
