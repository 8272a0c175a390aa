<!-- The robot, its table and the drop bin (models/bin.xml), no tools. -->
<mujoco model="bin">
  <include file="../models/table.xml"/>
  <include file="../models/ur5_2f85.xml"/>
  <include file="../models/bin.xml"/>
</mujoco>
