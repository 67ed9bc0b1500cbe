<?xml version="1.0"?>
<!-- The bundled 1 m bar (assets/models/bar_1.0.urdf) turned a quarter turn about z: its long axis is
     its frame's y axis, so that at its rest pose (axis-aligned) two paper agents stand beside it, one
     at each end, with parallel arms reaching along world +x (as in tests/dynamics/cooperative_group_test).
     Its two grasp points are derived at the ends of its long axis, (0, +-0.5, 0). -->
<robot name="bar_along_y">
  <link name="body">
    <inertial>
      <mass value="4.0"/>
      <inertia ixx="0.33546667" ixy="0" ixz="0" iyy="0.00426667" iyz="0" izz="0.33546667"/>
    </inertial>
    <visual>
      <geometry><box size="0.08 1.0 0.08"/></geometry>
    </visual>
    <collision>
      <geometry><box size="0.08 1.0 0.08"/></geometry>
    </collision>
    <ferry_ellipsoid xyz="0 0 0" rpy="0 0 0" radii="0.0692820323027551 0.8660254037844386 0.0692820323027551"/>
  </link>
</robot>
