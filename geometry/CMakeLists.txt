# ferry::geometry: ellipsoid-union bodies, kinematic chains, exact predicates, FCL cross-checks, fitting.
# One source per line, so that parallel work on the module touches separate lines.
ferry_add_module(geometry
  SOURCES
    ellipsoid.cc
    point_queries.cc
    region_queries.cc
    random_rotation.cc
    kinematic_chain.cc
    mesh.cc
    fit.cc
    pair_queries.cc
    internal/fcl_adapter.cc
    query_io.cc
  PUBLIC_DEPS
    ferry::common
    Eigen3::Eigen
  PRIVATE_DEPS
    fcl
    assimp::assimp
    PkgConfig::QHULL
    urdfdom::urdfdom_model
    tinyxml2::tinyxml2
    nlohmann_json::nlohmann_json
)
