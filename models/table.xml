<!--
  Physics and rendering settings shared by every scene, and the table the robot stands on.
  The table top is the plane z = 0; the UR5 base sits on it at the origin, facing +x.
-->
<mujoco model="table">
  <compiler angle="radian" autolimits="true"/>
  <!-- 2 ms step; elliptic friction cones with impratio 10 make friction nearly hard, which is what
       keeps a pinched object from creeping out of the pads (soft pyramidal cones let it slip). -->
  <option timestep="0.002" cone="elliptic" impratio="10" integrator="Euler"/>
  <size nconmax="300" njmax="1500" nstack="1000000"/>
  <!-- Fixed extent so the depth buffer's near/far planes (znear, zfar x extent = 1 cm, 4 m) do not
       depend on what is in the scene; 24-bit depth then resolves ~2 um at 0.5 m. -->
  <statistic extent="2" center="0.45 0 0.2"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality offsamples="0" shadowsize="0"/>
    <map znear="0.005" zfar="2"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.5 0.5 0.5"/>
  </visual>
  <asset>
    <material name="table_mat" rgba="0.55 0.45 0.35 1"/>
    <material name="steel" rgba="0.78 0.8 0.83 1" specular="0.9" shininess="0.8" reflectance="0.2"/>
    <!-- Matte light-grey printed plastic (the graded object set, src/tools/graded.rs): grey, so
         colour segmentation finds it as it finds steel; no reflectance, so no specular holes. -->
    <material name="plastic" rgba="0.6 0.6 0.58 1" specular="0.1" shininess="0.1"/>
  </asset>
  <worldbody>
    <light name="top" pos="0.45 0 1.5" dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <geom name="table" type="box" pos="0.4 0 -0.025" size="0.7 0.8 0.025" material="table_mat"
          contype="1" conaffinity="3" friction="0.6 0.005 0.0001"
          solref="0.004 1" solimp="0.95 0.99 0.001"/>
    <camera name="overview" pos="1.3 0.9 0.9" xyaxes="-0.57 0.82 0 -0.35 -0.24 0.9" fovy="50"/>
  </worldbody>
</mujoco>
