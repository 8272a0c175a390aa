<!-- The robot, its table, and a 2 x 10 x 150 mm stainless-steel bar (7,900 kg/m^3) lying flat
     under the wrist camera of the home pose. -->
<mujoco model="bar">
  <include file="../models/table.xml"/>
  <include file="../models/ur5_2f85.xml"/>
  <worldbody>
    <body name="bar" pos="0.5 0 0.001">
      <freejoint name="bar_free"/>
      <geom name="bar_geom" type="box" size="0.005 0.075 0.001" density="7900" material="steel"
            contype="1" conaffinity="3" friction="0.4 0.005 0.0001"
            solref="0.004 1" solimp="0.95 0.99 0.001"/>
    </body>
  </worldbody>
</mujoco>
