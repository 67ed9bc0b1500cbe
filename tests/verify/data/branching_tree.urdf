<?xml version="1.0"?>
<!-- A test tree for the verifier's own URDF reader (verify/internal/urdf_model.h): a link with two
     child joints (the coordinate order follows the document), a continuous joint, a prismatic joint
     below a revolute one, rotated joint and inertial frames, and a joint declared before its parent
     link. Not a physical robot; only its kinematics and mass properties matter. -->
<robot name="branching_tree">
  <joint name="slide" type="prismatic">
    <parent link="root"/>
    <child link="cart"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.2 0.1 -0.4"/>
    <axis xyz="0.3 0.4 0.5"/>
    <limit lower="-2" upper="2" effort="200" velocity="2"/>
  </joint>
  <link name="root"/>
  <link name="cart">
    <inertial>
      <origin xyz="0.05 0.0 0.02" rpy="0.3 0 0.1"/>
      <mass value="4"/>
      <inertia ixx="0.1" ixy="0.01" ixz="0" iyy="0.2" iyz="0.02" izz="0.15"/>
    </inertial>
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <joint name="left_turn" type="revolute">
    <parent link="cart"/>
    <child link="left"/>
    <origin xyz="0 0.2 0.1" rpy="0 0.5 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="50" velocity="3"/>
  </joint>
  <joint name="right_spin" type="continuous">
    <parent link="cart"/>
    <child link="right"/>
    <origin xyz="0 -0.2 0.1" rpy="-0.3 0 0.2"/>
    <axis xyz="1 1 0"/>
    <limit effort="20" velocity="5"/>
  </joint>
  <link name="left">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <collision><origin xyz="0.1 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="left_extend" type="prismatic">
    <parent link="left"/>
    <child link="left_tip"/>
    <origin xyz="0.2 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="30" velocity="1"/>
  </joint>
  <link name="left_tip">
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <link name="right">
    <inertial>
      <origin xyz="0 0.1 0.05" rpy="0.1 0.2 0.3"/>
      <mass value="0.8"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0.0002" iyy="0.003" iyz="0" izz="0.004"/>
    </inertial>
    <collision><origin xyz="0 0.1 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
</robot>
