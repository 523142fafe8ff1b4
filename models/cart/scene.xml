<!-- A cart on a rail: what videos of the linear engine show. The cart's slide joints x, y, z
     take the displacements dx_1..dx_3 of the linear plant (a 1-DOF run moves it along the rail,
     the x axis). The body "handle" is the end effector the overlays attach to. Cameras: side,
     top, front, ee (rides with the cart). The tests film tests/data/render/cart_with_beacon.xml,
     this scene with a yellow beacon that shows whether frames are upright. -->
<mujoco model="cart">
  <compiler angle="radian"/>
  <option timestep="0.001" gravity="0 0 0"/>
  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.4 0.4 0.4" specular="0 0 0"/>
    <quality shadowsize="2048"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.30 0.33 0.36" rgb2="0.24 0.26 0.29"
             width="256" height="256"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0.05"/>
    <material name="rail" rgba="0.55 0.57 0.60 1"/>
    <material name="cart" rgba="0.20 0.45 0.75 1"/>
    <material name="handle" rgba="0.85 0.85 0.85 1"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0.5 -1 3" dir="0 0.3 -1" directional="true" castshadow="true"
           diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" size="4 4 0.05" material="floor"/>
    <geom name="rail" type="box" pos="0.5 0 0.03" size="1.2 0.03 0.03" material="rail"/>
    <geom name="stop_low" type="box" pos="-0.72 0 0.08" size="0.02 0.06 0.08" material="rail"/>
    <geom name="stop_high" type="box" pos="1.72 0 0.08" size="0.02 0.06 0.08" material="rail"/>
    <camera name="side" pos="0.5 -2.1 0.8" xyaxes="1 0 0 0 0.2 1"/>
    <camera name="top" pos="0.5 0 3.2" xyaxes="1 0 0 0 1 0"/>
    <camera name="front" pos="3.2 0 0.9" xyaxes="0 1 0 -0.3 0 1"/>
    <body name="cart" pos="0 0 0.11">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="z" type="slide" axis="0 0 1"/>
      <geom name="cart" type="box" size="0.12 0.08 0.05" material="cart" mass="10"/>
      <camera name="ee" pos="-0.6 -0.9 0.5" mode="targetbody" target="handle"/>
      <body name="handle" pos="0 0 0.12">
        <geom name="grip" type="capsule" fromto="0 -0.06 0 0 0.06 0" size="0.02"
              material="handle"/>
        <geom name="stem" type="cylinder" fromto="0 0 -0.07 0 0 -0.02" size="0.012"
              material="handle"/>
      </body>
    </body>
  </worldbody>
</mujoco>
