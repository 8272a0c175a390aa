<!--
  UR5 arm with a Robotiq 2F-85-style parallel gripper and a wrist depth camera.
  Written for graspsim from published facts (see README "Robot model"):
  - UR5 standard DH parameters: d1 0.089159, a2 -0.425, a3 -0.39225, d4 0.10915, d5 0.09465, d6 0.0823 m;
    alpha = (pi/2, 0, 0, pi/2, -pi/2, 0). Each body frame below is DH frame i-1 moved by d_i, so the
    hinge of body i turns about its local z, and the next body is offset by a_i along x and turned
    by alpha_i about x. The flange site is DH frame 6.
  - Joint limits +-2pi (elbow +-pi), 180 deg/s; torque limits 150 Nm (base, shoulder, elbow), 28 Nm (wrists).
  - Link masses 4.0, 3.7, 8.393, 2.275, 1.219, 1.219, 0.1889 kg; inertias of rods/cylinders of the
    links' size.
  - 2F-85: stroke 0-85 mm (each finger slides 0-42.5 mm), pads 22 mm wide (y) x 19 mm tall (z) x 8 mm thick.
    The fingers are a coupled pair of slides (an equality keeps them symmetric, so the gripper centres
    the object like the real linkage) driven by one force-limited actuator.

  Collision bits: contype 2 / conaffinity 0 for robot geoms, so the robot never collides with itself
  but does with the table and objects (which use contype 1, conaffinity 3).

  Drives: arm joints are position servos (kp) with implicit joint damping and rotor armature (the
  reflected inertia of the harmonic drives, which also keeps the 2 ms explicit servo stable). The
  controller adds gravity compensation through qfrc_applied, as the UR controller does internally.
-->
<mujoco model="ur5_2f85">
  <default>
    <default class="ur5">
      <joint axis="0 0 1" limited="true" range="-6.2832 6.2832"/>
      <geom type="capsule" contype="2" conaffinity="0" rgba="0.7 0.72 0.75 1" group="1"/>
      <default class="ur5_big">
        <joint armature="0.2" damping="60"/>
        <position kp="2500" forcelimited="true" forcerange="-150 150" ctrllimited="true" ctrlrange="-6.2832 6.2832"/>
      </default>
      <default class="ur5_wrist">
        <joint armature="0.05" damping="12"/>
        <position kp="600" forcelimited="true" forcerange="-28 28" ctrllimited="true" ctrlrange="-6.2832 6.2832"/>
      </default>
    </default>
    <default class="gripper">
      <geom type="box" contype="2" conaffinity="0" rgba="0.15 0.15 0.17 1" group="1"/>
      <!-- Pads: stiff contacts (solref 4 ms = 2 timesteps, solimp 0.95-0.99) so a thin steel edge
           is pinched without sinking into the pad; friction 1.0 (rubber on steel) with torsional
           friction 5 mm (condim 4) so long tools held off their centre of mass do not spin. -->
      <default class="pad">
        <geom friction="1.0 0.005 0.0001" condim="4" solref="0.004 1" solimp="0.95 0.99 0.001"
              rgba="0.25 0.25 0.28 1"/>
      </default>
      <default class="finger">
        <joint type="slide" axis="1 0 0" limited="true" range="0 0.0425" armature="0.02" damping="600"
               solreflimit="0.004 1" solimplimit="0.95 0.99 0.001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" pos="0 0 0" quat="0 0 0 1" childclass="ur5">
      <inertial pos="0 0 0.03" mass="4.0" diaginertia="0.0061 0.0061 0.0112"/>
      <geom name="base_geom" type="cylinder" pos="0 0 0.043" size="0.075 0.043"/>
      <body name="shoulder_link" pos="0 0 0.089159">
        <inertial pos="0 0 0" mass="3.7" diaginertia="0.0103 0.0103 0.0067"/>
        <joint name="shoulder_pan" class="ur5_big"/>
        <geom name="shoulder_geom" type="cylinder" pos="0 0 -0.01" size="0.06 0.05"/>
        <body name="upper_arm_link" pos="0 0 0" quat="0.70710678118654752 0.70710678118654752 0 0">
          <inertial pos="-0.2125 0 0.135" mass="8.393" diaginertia="0.0105 0.1276 0.1276"/>
          <joint name="shoulder_lift" class="ur5_big"/>
          <geom name="shoulder_housing" type="cylinder" pos="0 0 0.07" size="0.06 0.07"/>
          <geom name="upper_arm_tube" fromto="0 0 0.135 -0.425 0 0.135" size="0.045"/>
          <geom name="elbow_housing" type="cylinder" fromto="-0.425 0 0.0165 -0.425 0 0.15" size="0.05"/>
          <body name="forearm_link" pos="-0.425 0 0">
            <inertial pos="-0.196 0 0.0165" mass="2.275" diaginertia="0.0018 0.0292 0.0292"/>
            <joint name="elbow" class="ur5_big" range="-3.1416 3.1416"/>
            <geom name="forearm_tube" fromto="-0.05 0 0.0165 -0.36 0 0.0165" size="0.038"/>
            <body name="wrist_1_link" pos="-0.39225 0 0.10915">
              <inertial pos="0 0 -0.02" mass="1.219" diaginertia="0.0026 0.0026 0.0022"/>
              <joint name="wrist_1" class="ur5_wrist"/>
              <geom name="wrist_1_geom" fromto="0 0 -0.0927 0 0 0.0" size="0.04"/>
              <body name="wrist_2_link" pos="0 -0.09465 0" quat="0.70710678118654752 0.70710678118654752 0 0">
                <inertial pos="0 0 0" mass="1.219" diaginertia="0.0026 0.0026 0.0022"/>
                <joint name="wrist_2" class="ur5_wrist"/>
                <geom name="wrist_2_geom" fromto="0 0 -0.04 0 0 0.04" size="0.04"/>
                <body name="wrist_3_link" pos="0 0.0823 0" quat="0.70710678118654752 -0.70710678118654752 0 0">
                  <inertial pos="0 0 -0.01" mass="0.1889" diaginertia="0.00013 0.00013 0.00018"/>
                  <joint name="wrist_3" class="ur5_wrist"/>
                  <geom name="flange_geom" type="cylinder" pos="0 0 -0.01" size="0.0375 0.01"/>
                  <site name="flange" pos="0 0 0" size="0.005" rgba="1 0 0 1"/>

                  <!-- Gripper: +z is the approach axis, the fingers close along x. -->
                  <body name="gripper" pos="0 0 0" childclass="gripper">
                    <inertial pos="0 0 0.06" mass="0.8" diaginertia="0.0012 0.0012 0.0008"/>
                    <geom name="coupling" type="cylinder" pos="0 0 0.005" size="0.0375 0.005"/>
                    <geom name="palm" pos="0 0 0.05" size="0.045 0.03 0.04"/>
                    <geom name="camera_housing" pos="0 0.05 0.035" size="0.045 0.0125 0.0125" rgba="0.2 0.2 0.22 1"/>
                    <!-- Wrist depth camera (RealSense-class): looks along +z (MuJoCo cameras look down
                         their -z, hence the half turn about x); image columns run along x, the
                         fingers' closing direction. Vertical FOV 45 deg; minimum range 0.15 m is
                         applied by the sensor model in src/camera. -->
                    <camera name="wrist_cam" pos="0 0.05 0.048" quat="0 1 0 0" fovy="45"/>
                    <site name="tcp" pos="0 0 0.14" size="0.004" rgba="0 1 0 1"/>
                    <body name="left_finger" pos="0 0 0">
                      <inertial pos="0.01 0 0.12" mass="0.05" diaginertia="2e-5 2e-5 1e-5"/>
                      <joint name="left_finger_slide" class="finger"/>
                      <geom name="left_finger_link" pos="0.012 0 0.11" size="0.006 0.011 0.022"/>
                      <geom name="left_pad" class="pad" pos="0.004 0 0.14" size="0.004 0.011 0.0095"/>
                    </body>
                    <body name="right_finger" pos="0 0 0">
                      <inertial pos="-0.01 0 0.12" mass="0.05" diaginertia="2e-5 2e-5 1e-5"/>
                      <joint name="right_finger_slide" class="finger" axis="-1 0 0"/>
                      <geom name="right_finger_link" pos="-0.012 0 0.11" size="0.006 0.011 0.022"/>
                      <geom name="right_pad" class="pad" pos="-0.004 0 0.14" size="0.004 0.011 0.0095"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- The base stands on the table: a permanent contact that would only cost solver time. -->
    <exclude body1="world" body2="base"/>
  </contact>

  <equality>
    <!-- Couples the fingers like the 2F-85 linkage; stiff so 60 N of grip barely stretches it. -->
    <joint name="finger_coupling" joint1="right_finger_slide" joint2="left_finger_slide"
           polycoef="0 1 0 0 0" solref="0.004 1" solimp="0.95 0.99 0.001"/>
  </equality>

  <actuator>
    <position name="shoulder_pan" joint="shoulder_pan" class="ur5_big"/>
    <position name="shoulder_lift" joint="shoulder_lift" class="ur5_big"/>
    <position name="elbow" joint="elbow" class="ur5_big" ctrlrange="-3.1416 3.1416"/>
    <position name="wrist_1" joint="wrist_1" class="ur5_wrist"/>
    <position name="wrist_2" joint="wrist_2" class="ur5_wrist"/>
    <position name="wrist_3" joint="wrist_3" class="ur5_wrist"/>
    <!-- Force-limited finger drive: a stiff position servo on the half-opening whose force is
         clipped to 120 N; the coupling splits it, so each pad squeezes with ~60 N (the 2F-85 is
         rated 20-235 N). "Close" commands -0.02 m, below the 0 mm stop, so the drive saturates
         and grips with the full limited force whatever the object's width. -->
    <position name="gripper" joint="left_finger_slide" kp="3000" ctrllimited="true" ctrlrange="-0.02 0.0425"
              forcelimited="true" forcerange="-120 120"/>
  </actuator>
</mujoco>
