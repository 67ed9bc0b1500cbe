<?xml version="1.0"?>
<!-- The object of Verginis & Dimarogonas (IFAC 2017), Sec. 5: a rigid 0.1 m cube, 0.5 kg
     (500 kg/m^3), inertia (1/12) m (0.1^2 + 0.1^2) about every axis. Its collision volume is one
     sphere, as in the paper: the cube's minimum-volume enclosing ellipsoid, r = 0.05 sqrt 3. -->
<robot name="cube_0.1">
  <material name="object_orange"><color rgba="0.95 0.55 0.10 1"/></material>
  <link name="body">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.000833333" ixy="0" ixz="0" iyy="0.000833333" iyz="0" izz="0.000833333"/>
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
  <link name="handle"><inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>
  <joint name="handle_joint" type="fixed"><parent link="body"/><child link="handle"/></joint>
</robot>
