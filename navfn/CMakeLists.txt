# Module navfn: the navigation function (5), the point-world pair terms, the control law (6) and the
# round simulation. One source per line.
ferry_add_module(navfn
  SOURCES
    point_world.cc
    navigation_function.cc
    cooperative_navigation.cc
    controller.cc
    round_executor.cc
  PUBLIC_DEPS
    ferry::geometry
    ferry::scenario
    ferry::dynamics
    Eigen3::Eigen
)
