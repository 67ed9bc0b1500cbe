<?xml version="1.0"?>
<!-- A rigid beam for cooperative transportation (docs/scenario.md, "Cooperative objects"): 1.0 m
     long along its frame's y axis, 0.08 m wide and 0.16 m tall, so that its grasp points (the centres
     of its end faces) are 0.08 m above the ground, where a paper agent reaches them with its arm 0.34
     rad clear of its lower limit; 4 kg (312.5 kg/m^3), inertia of a solid box (1/12) m (b^2 + c^2). Lying along y at its rest pose (axis-aligned), two paper
     agents stand beside it, one at each end, with parallel arms reaching along world +x (the arm
     swings in the agent's x-z plane only). Its collision volume is the box's minimum-volume enclosing
     ellipsoid, semi-axes sqrt 3 times the half extents. Its two grasp points are derived at the ends
     of its long axis, (0, -+0.5, 0). -->
<robot name="bar_1.0_along_y">
  <material name="bar_blue"><color rgba="0.20 0.45 0.85 1"/></material>
  <link name="body">
    <inertial>
      <mass value="4.0"/>
      <inertia ixx="0.34253333" ixy="0" ixz="0" iyy="0.01066667" iyz="0" izz="0.33546667"/>
    </inertial>
    <visual>
      <geometry><box size="0.08 1.0 0.16"/></geometry>
      <material name="bar_blue"/>
    </visual>
    <collision>
      <geometry><box size="0.08 1.0 0.16"/></geometry>
    </collision>
    <ferry_ellipsoid xyz="0 0 0" rpy="0 0 0" radii="0.0692820323027551 0.8660254037844386 0.1385640646055102"/>
  </link>
</robot>
