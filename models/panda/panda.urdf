<?xml version="1.0"?>
<!-- Franka Emika Panda arm for graspsim, written here from Franka's published kinematics:
     the modified (Craig) Denavit-Hartenberg table (a, d, alpha per joint; flange d = 0.107 m),
     joint position limits, velocity limits (2.175 / 2.61 rad/s) and torque limits (87 / 12 N m).
     Link geometry and mass are ours: one cylinder per link shell, sized from the published
     dimensions, masses summing to the datasheet's ~18 kg, inertia of a solid cylinder.
     Not Franka's meshes or identified dynamics. Joint i's origin is Rx(alpha) Tx(a) Tz(d):
     xyz = (a, -d sin alpha, d cos alpha), rpy = (alpha, 0, 0), axis z. -->
<robot name="panda">
  <link name="panda_link0">
    <inertial><origin xyz="0 0 0.07" rpy="0 0 0"/><mass value="2.9"/><inertia ixx="0.00734667" iyy="0.00734667" izz="0.00522" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.07" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.14"/></geometry></collision>
  </link>
  <link name="panda_link1">
    <inertial><origin xyz="0 0 -0.095" rpy="0 0 0"/><mass value="2.7"/><inertia ixx="0.0105525" iyy="0.0105525" izz="0.00486" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.095" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.19"/></geometry></collision>
  </link>
  <link name="panda_link2">
    <inertial><origin xyz="0 -0.08 0" rpy="1.5707963268 0 0"/><mass value="2.7"/><inertia ixx="0.00819" iyy="0.00819" izz="0.00486" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 -0.08 0" rpy="1.5707963268 0 0"/><geometry><cylinder radius="0.06" length="0.16"/></geometry></collision>
  </link>
  <link name="panda_link3">
    <inertial><origin xyz="0 0 -0.06" rpy="0 0 0"/><mass value="2.4"/><inertia ixx="0.004695" iyy="0.004695" izz="0.00363" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry></collision>
  </link>
  <link name="panda_link4">
    <inertial><origin xyz="-0.04 0.07 0" rpy="1.5707963268 0 0"/><mass value="2.4"/><inertia ixx="0.005735" iyy="0.005735" izz="0.00363" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="-0.04 0.07 0" rpy="1.5707963268 0 0"/><geometry><cylinder radius="0.055" length="0.14"/></geometry></collision>
  </link>
  <link name="panda_link5">
    <inertial><origin xyz="0 0 -0.12" rpy="0 0 0"/><mass value="2.6"/><inertia ixx="0.014105" iyy="0.014105" izz="0.00325" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.12" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.24"/></geometry></collision>
  </link>
  <link name="panda_link6">
    <inertial><origin xyz="0.045 0 0" rpy="0 1.5707963268 0"/><mass value="1.5"/><inertia ixx="0.00227188" iyy="0.00227188" izz="0.00151875" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.045 0 0" rpy="0 1.5707963268 0"/><geometry><cylinder radius="0.045" length="0.11"/></geometry></collision>
  </link>
  <link name="panda_link7">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.0005375" iyy="0.0005375" izz="0.0004" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.09"/></geometry></collision>
  </link>
  <link name="panda_link8">
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/><child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/><child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/><child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/><child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/><child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/><child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/><child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
