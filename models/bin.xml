<!--
  The drop bin: a low open box of 3 mm walls, 200 x 150 mm inside, 60 mm tall, standing on
  the table at (0.10, 0.45), left of the robot and outside the wrist camera's working area
  (the home-pose camera looks at about (0.44, 0.11); tools are dropped around (0.50, 0.00)).
  Site bin_drop marks where the gripper should open, 0.15 m above the bin floor.
  Walls use the object collision bits (contype 1, conaffinity 3) so both tools and the robot
  collide with them.
-->
<mujoco model="bin">
  <asset>
    <material name="bin_mat" rgba="0.2 0.35 0.6 1" specular="0.3"/>
  </asset>
  <worldbody>
    <body name="bin" pos="0.1 0.45 0">
      <geom name="bin_floor" type="box" pos="0 0 0.0015" size="0.103 0.078 0.0015" material="bin_mat"
            contype="1" conaffinity="3" friction="0.6 0.005 0.0001"/>
      <geom name="bin_wall_xp" type="box" pos="0.1015 0 0.03" size="0.0015 0.078 0.03" material="bin_mat"
            contype="1" conaffinity="3"/>
      <geom name="bin_wall_xn" type="box" pos="-0.1015 0 0.03" size="0.0015 0.078 0.03" material="bin_mat"
            contype="1" conaffinity="3"/>
      <geom name="bin_wall_yp" type="box" pos="0 0.0765 0.03" size="0.103 0.0015 0.03" material="bin_mat"
            contype="1" conaffinity="3"/>
      <geom name="bin_wall_yn" type="box" pos="0 -0.0765 0.03" size="0.103 0.0015 0.03" material="bin_mat"
            contype="1" conaffinity="3"/>
      <site name="bin_drop" pos="0 0 0.15" size="0.005" rgba="0.2 0.35 0.6 0.5"/>
    </body>
  </worldbody>
</mujoco>
