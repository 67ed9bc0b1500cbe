<?xml version="1.0"?>
<!-- A rigid bar for cooperative transportation (docs/scenario.md, "Cooperative objects"): 1.0 m x
     0.08 m x 0.08 m, 4 kg (625 kg/m^3), inertia of a solid box (1/12) m (b^2 + c^2) about each axis.
     Its collision volume is the box's minimum-volume enclosing ellipsoid, semi-axes sqrt 3 times
     the half extents. Its two grasp points are derived at the ends of its long axis. -->
<robot name="bar_1.0">
  <material name="bar_blue"><color rgba="0.20 0.45 0.85 1"/></material>
  <link name="body">
    <inertial>
      <mass value="4.0"/>
      <inertia ixx="0.00426667" ixy="0" ixz="0" iyy="0.33546667" iyz="0" izz="0.33546667"/>
    </inertial>
    <visual>
      <geometry><box size="1.0 0.08 0.08"/></geometry>
      <material name="bar_blue"/>
    </visual>
    <collision>
      <geometry><box size="1.0 0.08 0.08"/></geometry>
    </collision>
    <ferry_ellipsoid xyz="0 0 0" rpy="0 0 0" radii="0.8660254037844386 0.0692820323027551 0.0692820323027551"/>
  </link>
</robot>
