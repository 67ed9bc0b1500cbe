<?xml version="1.0"?>
<!-- The agent of Verginis & Dimarogonas (IFAC 2017), Sec. 5: a cubic mobile base 0.3 x 0.3 x 0.3 m
     moving in the x-y plane and two rigid rectangular links 0.05 x 0.05 x 0.3 m joined by a revolute
     joint about the negative y-axis. Generalized coordinates q = [x, y, theta]: (x, y) is the base's
     centre of mass in the plane, theta the joint angle (0: arm horizontal, forward along +x;
     theta > 0 raises the tip).
     Layout: the first link is a boom fixed on the base top, from the base centre 0.3 m forward
     (axis 0.325 m above the ground); the joint sits at the boom tip; the second link is the arm,
     whose tip is the end-effector `ee`.
     Masses (stated, physically sensible): base 13.5 kg (0.3 m cube at 500 kg/m^3), boom and arm
     2.0 kg each (aluminium, 2700 kg/m^3), carriage 0.5 kg, end-effector 0.01 kg; inertias are those
     of solid boxes about their centres.
     Collision volume: 6 spheres, as in the paper: the base's circumscribed sphere (r = 0.15 sqrt 3),
     two spheres circumscribing the halves of the boom, three circumscribing the thirds of the arm. -->
<!-- Test input: the paper's agent whose arm and end-effector weigh nothing, so joint theta moves no mass. -->
<robot name="paper_agent">
  <material name="base_blue"><color rgba="0.20 0.40 0.80 1"/></material>
  <material name="link_grey"><color rgba="0.70 0.70 0.72 1"/></material>

  <link name="world"/>

  <joint name="x" type="prismatic">
    <parent link="world"/>
    <child link="carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100" upper="100" effort="1000" velocity="5"/>
  </joint>

  <!-- The x carriage of the planar base drive (a gantry-like idealisation of "moves in x-y"). -->
  <link name="carriage">
    <inertial>
      <origin xyz="0 0 0.15"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>

  <joint name="y" type="prismatic">
    <parent link="carriage"/>
    <child link="base"/>
    <axis xyz="0 1 0"/>
    <limit lower="-100" upper="100" effort="1000" velocity="5"/>
  </joint>

  <link name="base">
    <inertial>
      <origin xyz="0 0 0.15"/>
      <mass value="13.5"/>
      <!-- (1/12) m (0.3^2 + 0.3^2) -->
      <inertia ixx="0.2025" ixy="0" ixz="0" iyy="0.2025" iyz="0" izz="0.2025"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.15"/>
      <geometry><box size="0.3 0.3 0.3"/></geometry>
      <material name="base_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.15"/>
      <geometry><sphere radius="0.2598076211353316"/></geometry>
    </collision>
  </link>

  <joint name="boom_mount" type="fixed">
    <parent link="base"/>
    <child link="boom"/>
    <origin xyz="0 0 0.325"/>
  </joint>

  <link name="boom">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="2.0"/>
      <!-- ixx = (1/12) m (0.05^2 + 0.05^2); iyy = izz = (1/12) m (0.3^2 + 0.05^2) -->
      <inertia ixx="0.000833333" ixy="0" ixz="0" iyy="0.0154166667" iyz="0" izz="0.0154166667"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0"/>
      <geometry><box size="0.3 0.05 0.05"/></geometry>
      <material name="link_grey"/>
    </visual>
    <!-- each sphere circumscribes a 0.15 x 0.05 x 0.05 half: r = sqrt(0.075^2 + 2 * 0.025^2) -->
    <collision>
      <origin xyz="0.075 0 0"/>
      <geometry><sphere radius="0.0829156197588850"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.225 0 0"/>
      <geometry><sphere radius="0.0829156197588850"/></geometry>
    </collision>
  </link>

  <joint name="theta" type="revolute">
    <parent link="boom"/>
    <child link="arm"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.3" upper="1.9" effort="100" velocity="3"/>
  </joint>

  <link name="arm">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="0"/>
      <inertia ixx="0.000833333" ixy="0" ixz="0" iyy="0.0154166667" iyz="0" izz="0.0154166667"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0"/>
      <geometry><box size="0.3 0.05 0.05"/></geometry>
      <material name="link_grey"/>
    </visual>
    <!-- each sphere circumscribes a 0.1 x 0.05 x 0.05 third: r = sqrt(0.05^2 + 2 * 0.025^2) -->
    <collision>
      <origin xyz="0.05 0 0"/>
      <geometry><sphere radius="0.0612372435695795"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.15 0 0"/>
      <geometry><sphere radius="0.0612372435695795"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.25 0 0"/>
      <geometry><sphere radius="0.0612372435695795"/></geometry>
    </collision>
  </link>

  <joint name="ee_mount" type="fixed">
    <parent link="arm"/>
    <child link="ee"/>
    <origin xyz="0.3 0 0"/>
  </joint>

  <link name="ee">
    <inertial>
      <mass value="0"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>

  <ferry_end_effector link="ee"/>
</robot>
