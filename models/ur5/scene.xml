<!-- phrisim UR5 (CB3) scene: the arm of models/ur5/ur5.urdf on a table, with a handle at the
     flange and a force/torque sensor at its grip. MuJoCo 2.2 syntax. Body frames are the URDF
     link frames (joint i on the local z axis); tests check masses, axes and kinematics against
     the URDF and the DH closed form. Self-contained: textures are built in, no files needed.
     Joints are driven by torque motors limited to the UR5's ratings (phrisim computes the
     torques: computed-torque control); keyframe "home" is phrisim's start pose. -->
<mujoco model="ur5_phrisim">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <size nkey="1"/>
  <visual>
    <global offwidth="1920" offheight="1080"/>
    <quality shadowsize="4096"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.4 0.4 0.4"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.85" rgb2="0.1 0.12 0.15"
             width="256" height="256"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.32 0.34 0.36" rgb2="0.26 0.28 0.3"
             width="512" height="512"/>
    <material name="floor" texture="floor" texrepeat="8 8" reflectance="0.1"/>
    <material name="table" rgba="0.55 0.42 0.3 1"/>
    <material name="ur_blue" rgba="0.45 0.68 0.82 1" specular="0.4" shininess="0.5"/>
    <material name="ur_grey" rgba="0.75 0.77 0.79 1" specular="0.5" shininess="0.6"/>
    <material name="ur_dark" rgba="0.2 0.2 0.22 1"/>
    <material name="handle" rgba="0.95 0.55 0.1 1"/>
  </asset>

  <default>
    <geom contype="0" conaffinity="0"/>
    <!-- armature: the motors' rotor inertia reflected through the ~100:1 drives (as in MuJoCo
         Menagerie's UR5e); without it the wrist is too light for the one-step-late force
         compensation of a human torque (docs/ur5-model.md). -->
    <joint type="hinge" axis="0 0 1" armature="0.1" damping="0"/>
    <motor ctrllimited="true"/>
  </default>

  <worldbody>
    <light name="key" pos="1.5 -1.5 3" dir="-0.5 0.5 -1" diffuse="0.5 0.5 0.5" castshadow="true"/>
    <light name="fill" directional="true" pos="0 0 3" dir="0 0 -1" diffuse="0.3 0.3 0.3"
           castshadow="false"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="floor"/>
    <body name="table" pos="0 -0.15 0">
      <geom name="table_top" type="box" pos="0 0 0.725" size="0.7 0.5 0.025" material="table"/>
      <geom name="table_leg1" type="box" pos="0.65 0.45 0.35" size="0.025 0.025 0.35" material="table"/>
      <geom name="table_leg2" type="box" pos="-0.65 0.45 0.35" size="0.025 0.025 0.35" material="table"/>
      <geom name="table_leg3" type="box" pos="0.65 -0.45 0.35" size="0.025 0.025 0.35" material="table"/>
      <geom name="table_leg4" type="box" pos="-0.65 -0.45 0.35" size="0.025 0.025 0.35" material="table"/>
    </body>

    <!-- side: the arm from table top to elbow fills more than half the picture's height -->
    <camera name="side" pos="-0.05 -1.25 1.12" xyaxes="1 0 0 0 0.1 1" fovy="45"/>
    <camera name="front" pos="2.2 -0.3 1.45" xyaxes="0 1 0 -0.25 0 0.97" fovy="45"/>
    <camera name="top" pos="0 -0.3 3.0" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="ee" mode="targetbody" target="handle" pos="0.5 -1.1 1.4" fovy="40"/>

    <!-- Robot base: DH frame 0, on the table top (z = 0.75). -->
    <body name="base" pos="0 0 0.75">
      <inertial pos="0 0 0.025" mass="4.0" diaginertia="0.00443333 0.00443333 0.0072"/>
      <geom name="base_geom" type="cylinder" pos="0 0 0.025" size="0.075 0.025" material="ur_grey"/>
      <body name="shoulder_link" pos="0 0 0">
        <joint name="shoulder_pan_joint" range="-6.283185307179586 6.283185307179586"/>
        <inertial pos="0 -0.00193 0.063549" mass="3.7" diaginertia="0.0102675 0.0102675 0.00666"/>
        <geom type="cylinder" pos="0 0 0.05" size="0.06 0.045" material="ur_grey"/>
        <geom type="cylinder" pos="0 -0.06 0.089159" euler="1.5707963267948966 0 0" size="0.06 0.065"
              material="ur_blue"/>
        <body name="upper_arm_link" pos="0 0 0.089159" euler="1.5707963267948966 0 0">
          <joint name="shoulder_lift_joint" range="-6.283185307179586 6.283185307179586"/>
          <inertial pos="-0.2125 0 0.11336" mass="8.393" diaginertia="0.0151074 0.133886 0.133886"/>
          <geom type="capsule" fromto="-0.03 0 0.136 -0.395 0 0.136" size="0.05" material="ur_grey"/>
          <geom type="cylinder" pos="-0.425 0 0.075" size="0.05 0.065" material="ur_blue"/>
          <body name="forearm_link" pos="-0.425 0 0">
            <joint name="elbow_joint" range="-3.141592653589793 3.141592653589793"/>
            <inertial pos="-0.24225 0 0.0265" mass="2.275" diaginertia="0.00284375 0.0305912 0.0305912"/>
            <geom type="capsule" fromto="-0.03 0 0.02 -0.36 0 0.02" size="0.04" material="ur_grey"/>
            <geom type="cylinder" pos="-0.39225 0 0.06" size="0.045 0.055" material="ur_blue"/>
            <body name="wrist_1_link" pos="-0.39225 0 0">
              <joint name="wrist_1_joint" range="-6.283185307179586 6.283185307179586"/>
              <inertial pos="0 -0.01634 0.10735" mass="1.219" diaginertia="0.00207992 0.00207992 0.00123424"/>
              <geom type="cylinder" pos="0 -0.05 0.10915" euler="1.5707963267948966 0 0" size="0.045 0.05"
                    material="ur_blue"/>
              <body name="wrist_2_link" pos="0 0 0.10915" euler="1.5707963267948966 0 0">
                <joint name="wrist_2_joint" range="-6.283185307179586 6.283185307179586"/>
                <inertial pos="0 0.01634 0.09285" mass="1.219" diaginertia="0.00207992 0.00207992 0.00123424"/>
                <geom type="cylinder" pos="0 0.04 0.09465" euler="1.5707963267948966 0 0" size="0.045 0.045"
                      material="ur_blue"/>
                <body name="wrist_3_link" pos="0 0 0.09465" euler="-1.5707963267948966 0 0">
                  <joint name="wrist_3_joint" range="-6.283185307179586 6.283185307179586"/>
                  <inertial pos="0 0 0.081141" mass="0.1879" diaginertia="8.46959e-05 8.46959e-05 0.000132117"/>
                  <geom type="cylinder" pos="0 0 0.07" size="0.0375 0.0123" material="ur_dark"/>
                  <site name="flange" pos="0 0 0.0823" size="0.005"/>
                  <!-- Handle: grip point = centre of mass = force/torque sensor site, so the
                       human's force (xfrc_applied acts at the body's centre of mass) makes no
                       moment about the sensor. -->
                  <body name="handle" pos="0 0 0.1423">
                    <inertial pos="0 0 0" mass="0.2" diaginertia="0.000186667 0.000186667 0.00004"/>
                    <geom name="handle_grip" type="cylinder" pos="0 0 -0.01" size="0.02 0.05"
                          material="handle"/>
                    <site name="handle_site" pos="0 0 0" size="0.01" rgba="1 0.2 0.2 1"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="shoulder_pan" joint="shoulder_pan_joint" ctrlrange="-150 150"/>
    <motor name="shoulder_lift" joint="shoulder_lift_joint" ctrlrange="-150 150"/>
    <motor name="elbow" joint="elbow_joint" ctrlrange="-150 150"/>
    <motor name="wrist_1" joint="wrist_1_joint" ctrlrange="-28 28"/>
    <motor name="wrist_2" joint="wrist_2_joint" ctrlrange="-28 28"/>
    <motor name="wrist_3" joint="wrist_3_joint" ctrlrange="-28 28"/>
  </actuator>

  <sensor>
    <force name="handle_force" site="handle_site"/>
    <torque name="handle_torque" site="handle_site"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0.4695764301384231 -1.6476357829158497 1.8286221124193407 -1.7517826562983871 -1.5707963267948968 2.040372756933319"/>
  </keyframe>
</mujoco>
