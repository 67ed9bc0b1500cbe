# Module dynamics: library target ferry::dynamics (see ferry_add_module in cmake/FerryModule.cmake).
# One source per line, so that parallel work on the module touches separate lines.
ferry_add_module(dynamics
  SOURCES
    plant.cc
    rigid_body_terms.cc
    internal/ellipsoid_shape.cc
    manipulation.cc
    cooperative_group.cc
  PUBLIC_DEPS
    ferry::geometry
    ferry::scenario
    Eigen3::Eigen
  PRIVATE_DEPS
    PkgConfig::BULLET
)
