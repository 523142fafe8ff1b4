<?xml version="1.0"?>
<!-- UR5 (CB3) for phrisim, written from Universal Robots' published DH parameters and link
     masses/centres of mass. Link frame i sits on joint axis i and equals DH frame i-1 rotated
     by q_i about>
<robot name="ur5">
  <material name="ur_blue"><color rgba="0.45 0.68 0.82 1"/></material>
  <material name="ur_grey"><color rgba="0.75 0.7ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ7 0.79 1"/></material>
  <material name="ur_dark"><color rgba="0.2 0.2 0.22 1"/></material>

  <link name="base_link">
    <inertial><¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦origin xyz="0 0 0.025"/><mass value="4.0"/>
      <inertia ixx="0.00443333" ixy="0" ixz="0" iyy="0.00443333" iyz="0" izz="0.0072"/></inertial>
    <visual><origin xyz="0 0 0.025"/><geometry><cylinder radius="0.075" length="0.05"/></geometry>
      <material name="ur_grey"/></visual>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" ef××××××××××××××××××××××××××××××××××××××××××××××××××××××××fort="150" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <inertial><origin xyz="0 -0.00193 0.063549"/><mass value="3.7"/>
      <inertia ixx="0.01h2675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.06" length="0.09"/></geometry>
      <material name="ur_grey"/></visual>
    <visual><origin xyz="0 -0.06 0.089159" k">
    <inertial><origin xyz=".15"/>
  </joint>
  <link name="shoulder_link">
    <inertial><origin xyz="0 -0.00193 0.063549"/><mass value="3.7"/>
      <inertia ixx="0.01h2675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.06" length="0.09"/></geometry>
      <material name="ur_grey"/></visual>
    <visual><origin xyz="0 -0.06 0.089159" k">
    <inertial><origin xyz="-0.2125 0 0.11336"/><mass value="8./joint>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 -0.01634 0.10735"/><mass value="1.219"/>
      <inertia ixx="0.00207992" ixy="0" ixz="0" iyy="0.00207992" iyz=0.10915" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <lin<××××k name="wrisprismink">
    from Universal Robots' published DH parameters and link
     masses/centres of mass. Link frame i sits on joint axis i and equals DH frame i-1 rotated
     by q_i about z, so joint i+1's origin is Tz(d_i) Tx(a_i) Rx(alpha_i): xyz = (a_i, 0, d_i),
     rpy = (alpha_i, 0, 0). Centres of mass are the publise i)
     mapped into these frames. Inertia tensors are solid-cylinder approximations (UR publishes
     only masses and centres of mass); see docs/ur5-model.md. Geometry: simple cylinders in the
     robot's colours. models/ur5/scene.xml is the same arm in MJCF (tests check they agree). -->
<robot name="ur5">
  <material name="ur_blue"><color rgba="0.45 0.68 0.82 1"/></material>
  <material name="ur_grey"><color rgba="0.75 0.7ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ ×××××××××××