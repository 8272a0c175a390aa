<!-- The robot on its table, nothing else. -->
<mujoco model="empty">
  <include file="../models/table.xml"/>
  <include file="../models/ur5_2f85.xml"/>
</mujoco>
