<?xml version="1.0"?>
<!-- The bundled 0.1 m cube made of 500 kg (far too heavy for the bundled agent's arm). -->
<robot name="cube_0.1">
  <material name="object_orange"><color rgba="0.95 0.55 0.10 1"/></material>
  <link name="body">
    <inertial>
      <mass value="500"/>
      <inertia ixx="0.833333" ixy="0" ixz="0" iyy="0.833333" iyz="0" izz="0.833333"/>
    </inertial>
    <visual>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
      <material name="object_orange"/>
    </visual>
    <collision>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
    </collision>
    <ferry_ellipsoid xyz="0 0 0" rpy="0 0 0" radii="0.0866025403784439 0.0866025403784439 0.0866025403784439"/>
  </link>
</robot>
