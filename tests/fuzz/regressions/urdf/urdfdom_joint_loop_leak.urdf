<?xml version="1.0"?>
<!-- UR5 (CB3) for phrisim, written from Universal Robots' published DH parameters and link
     masses/centres of mass. Link frame i sits on joint axis i and equals DH frame i-1 rotated
     by q_i about z, so joint i+1's origin is Tz(d_i) Tx(a_i) Rx(alpha_i): xyz = (a_i, 0, d_i),
     rpy = (alpha_i, 0, 0). Centres of mass are the published ones (given in DH frame i)
     mapped into these frames. Inertia tensors are solid-cylinder approximations (UR publishes
     only masses and centres of mass); see docs/ur5-model.md. Geometry: simple cylinders in the
     robot's colours. models/ur5/scene.xml is the same arm in MJCF (tests check they agree). -->
<robot name="ur5">
  <material name="ur_blue"><color rgba="0.45 0.68 0.82 1"/></material>
  <material name="ur_grey"><color rgba="0.75 0.77 0.79 1"/></material>
  <material name="ur_dark"><color rgba="0.2 0.2 0.22 1"/></material>

  <link name="base_link">
    <inertial><origin xyz="0 0 0.025"/><mass value="4.0"/>
      <inertia ixx="0.00443333" ixy="0" ixz="0" iyy="0.00443333" iyz="0" izz="0.0072"/></inertial>
    <visual><origin xyz="0 0 0.025"/><geometry><cylinder radius="0.075" length="0.05"/></geometry>
      <material name="ur_grey"/></visual>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <inertial><origin xyz="0 -0.00193 0.063549"/><mass value="3.7"/>
      <inertia ixx="0.0102675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.06" length="0.09"/></geometry>
      <material name="ur_grey"/></visual>
    <visual><origin xyz="0 -0.06 0.089159" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.13"/></geometry><material name="ur_blue"/></visual>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link">
    <inertial><origin xyz="-0.2125 0 0.11336"/><mass value="8.393"/>
      <inertia ixx="0.0151074" ixy="0" ixz="0" iyy="0.133886" iyz="0" izz="0.133886"/></inertial>
    <visual><origin xyz="-0.2125 0 0.136" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.36"/></geometry><material name="ur_grey"/></visual>
    <visual><origin xyz="-0.425 0 0.075"/><geometry><cylinder radius="0.05" length="0.13"/></geometry>
      <material name="ur_blue"/></visual>
  </link>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
  </joint>
  <link name="forearm_link">
    <inertial><origin xyz="-0.24225 0 0.0265"/><mass value="2.275"/>
      <inertia ixx="0.00284375" ixy="0" ixz="0" iyy="0.0305912" iyz="0" izz="0.0305912"/></inertial>
    <visual><origin xyz="-0.196125 0 0.02" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.33"/></geometry><material name="ur_grey"/></visual>
    <visual><origin xyz="-0.39225 0 0.06"/><geometry><cylinder radius="0.045" length="0.11"/></geometry>
      <material name="ur_blue"/></visual>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 -0.01634 0.10735"/><mass value="1.219"/>
      <inertia ixx="0.00207992" ixy="0" ixz="0" iyy="0.00207992" iyz="0" izz="0.00123424"/></inertial>
    <visual><origin xyz="0 -0.05 0.10915" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry><material name="ur_blue"/></visual>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_2_link">
    <inertial><origin xyz="0 0.01634 0.09285"/><mass value="1.219"/>
      <inertia ixx="0.00207992" ixy="0" ixz="0" iyy="0.00207992" iyz="0" izz="0.00123424"/></inertial>
    <visual><origin xyz="0 0.04 0.09465" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry><material name="ur_blue"/></visual>
  </link>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_3_link">
    <inertial><origin xyz="0 0 0.081141"/><mass value="0.1879"/>
      <inertia ixx="8.46959e-05" ixy="0" ixz="0" iyy="8.46959e-05" iyz="0" izz="0.000132117"/></inertial>
    <visual><origin xyz="0 0 0.07"/><geometry><cylinder radius="0.0375" length="0.0246"/></geometry>
      <material name="ur_dark"/></visual>
  </link>

  <!-- Tool flange (DH frame 6) and the human's handle; the force/torque sensor sits at the
       handle's grip point, which is also its centre of mass. -->
  <joint name="flange_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="flange"/><origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
  <joint name="handle_joint" type="fixed">
    <parent link="flange"/><child link="handle"/><origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="handle">
    <inertial><origin xyz="0 0 0"/><mass value="0.2"/>
      <inertia ixx="0.000186667" ixy="0" ixz="0" iyy="0.000186667" iyz="0" izz="0.00004"/></inertial>
    <visual><origin xyz="0 0 -0.01"/><geometry><cylinder radius="0.02" length="0.1"/></geometry>
      <material name="ur_dark"/></visual>
  </link>
</robot>
