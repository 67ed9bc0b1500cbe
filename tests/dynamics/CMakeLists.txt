# Tests of dynamics/ (ferry_add_test).
ferry_add_test(rigid_body_terms_test SOURCES rigid_body_terms_test.cc LIBS ferry::dynamics)
ferry_add_test(plant_test SOURCES plant_test.cc LIBS ferry::dynamics)
ferry_add_test(manipulation_test SOURCES manipulation_test.cc LIBS ferry::dynamics)
# Unit test of an internal Bullet adapter: links Bullet itself.
ferry_add_test(ellipsoid_shape_test SOURCES ellipsoid_shape_test.cc LIBS ferry::dynamics PkgConfig::BULLET)
ferry_add_test(cooperative_group_test SOURCES cooperative_group_test.cc LIBS ferry::dynamics)
