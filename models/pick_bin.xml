<!--
  The pick bin of the `bin` scene: an open tray the tools lie in, 300 x 300 mm inside, 40 mm
  tall walls 4 mm thick on a 1.5 mm floor, centred on the drop region at (0.50, 0.00), where the
  home-pose wrist camera looks. Grasps are picked out over its walls into the drop bin
  (models/bin.xml). A tray this size holds the longest tools (about 190 mm) lying in any
  direction; 40 mm walls are the height of a common instrument tray.
  Walls and floor use the object collision bits (contype 1, conaffinity 3), so tools and the
  robot collide with them.
-->
<mujoco model="pick_bin">
  <asset>
    <material name="pick_bin_mat" rgba="0.62 0.66 0.7 1" specular="0.2"/>
  </asset>
  <worldbody>
    <body name="pick_bin" pos="0.5 0 0">
      <geom name="pick_bin_floor" type="box" pos="0 0 0.00075" size="0.154 0.154 0.00075" material="pick_bin_mat"
            contype="1" conaffinity="3" friction="0.6 0.005 0.0001" solref="0.004 1" solimp="0.95 0.99 0.001"/>
      <geom name="pick_bin_wall_xp" type="box" pos="0.152 0 0.02" size="0.002 0.154 0.02" material="pick_bin_mat"
            contype="1" conaffinity="3"/>
      <geom name="pick_bin_wall_xn" type="box" pos="-0.152 0 0.02" size="0.002 0.154 0.02" material="pick_bin_mat"
            contype="1" conaffinity="3"/>
      <geom name="pick_bin_wall_yp" type="box" pos="0 0.152 0.02" size="0.154 0.002 0.02" material="pick_bin_mat"
            contype="1" conaffinity="3"/>
      <geom name="pick_bin_wall_yn" type="box" pos="0 -0.152 0.02" size="0.154 0.002 0.02" material="pick_bin_mat"
            contype="1" conaffinity="3"/>
    </body>
  </worldbody>
</mujoco>
