<!-- Demo and reference scene for `ffdtb render` and `ffdtb bench render`: the vehicle hovering in
     front of a small apple tree on grass. The procedural orchard and farm come from scenes/. -->
<mujoco model="demo">
  <include file="../vehicle/aerial_manipulator.xml"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
    <quality offsamples="0" numslices="16" numstacks="8"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.3 0.3 0.3" specular="0 0 0"/>
    <map znear="0.01" zfar="50"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.9 0.93 0.97" width="256" height="256"/>
    <texture name="grass" type="2d" builtin="checker" rgb1="0.28 0.45 0.18" rgb2="0.32 0.5 0.2" width="256" height="256" mark="random" random="0.2" markrgb="0.35 0.55 0.25"/>
    <material name="grass" texture="grass" texrepeat="20 20"/>
    <material name="bark" rgba="0.4 0.28 0.18 1"/>
    <material name="leaf" rgba="0.2 0.5 0.15 1"/>
    <material name="apple" rgba="0.75 0.08 0.06 1" specular="0.4" shininess="0.6"/>
  </asset>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 10" dir="-0.3 0.4 -1" diffuse="0.8 0.78 0.72" castshadow="false"/>
    <geom name="ground" type="plane" size="20 20 0.1" material="grass"/>
    <body name="tree" pos="1.6 0 0">
      <geom name="trunk" type="cylinder" fromto="0 0 0 0 0 1.3" size="0.06" material="bark"/>
      <geom name="branch_a" type="capsule" fromto="0 0 1.0 -0.35 0.3 1.6" size="0.03" material="bark"/>
      <geom name="branch_b" type="capsule" fromto="0 0 1.1 -0.3 -0.35 1.7" size="0.03" material="bark"/>
      <geom name="canopy_a" type="ellipsoid" pos="-0.1 0.25 1.75" size="0.45 0.35 0.35" material="leaf"/>
      <geom name="canopy_b" type="ellipsoid" pos="0.05 -0.3 1.8" size="0.4 0.35 0.3" material="leaf"/>
      <geom name="canopy_c" type="ellipsoid" pos="0.15 0 2.05" size="0.4 0.4 0.3" material="leaf"/>
      <geom name="apple_0" type="sphere" pos="-0.45 0.15 1.45" size="0.04" material="apple"/>
      <geom name="apple_1" type="sphere" pos="-0.42 -0.25 1.55" size="0.037" material="apple"/>
      <geom name="apple_2" type="sphere" pos="-0.48 0.35 1.62" size="0.042" material="apple"/>
      <geom name="apple_3" type="sphere" pos="-0.38 -0.05 1.7" size="0.035" material="apple"/>
    </body>
    <camera name="overview" pos="-1.2 -2.2 2.2" xyaxes="0.87 -0.5 0 0.2 0.35 0.92" fovy="50"/>
  </worldbody>
</mujoco>
