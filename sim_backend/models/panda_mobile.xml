<!--
  panda_mobile: Franka Emika Panda + Franka Hand on a planar (x, y, yaw) base, a table and a
  handled object (kettle stand-in). Written for this project from public data only:

  * Arm kinematics: Franka's published modified-DH (Craig) table. Each link body is
    RotX(alpha) TransX(a) TransZ(d) from its parent, so body i has pos = (a, -sin(alpha) d,
    cos(alpha) d) and quat = rotX(alpha):
        j1  a=0       d=0.333  alpha=0      j5  a=-0.0825 d=0.384 alpha=-pi/2
        j2  a=0       d=0      alpha=-pi/2  j6  a=0       d=0     alpha=pi/2
        j3  a=0       d=0.316  alpha=pi/2   j7  a=0.088   d=0     alpha=pi/2
        j4  a=0.0825  d=0      alpha=pi/2   flange d=0.107; hand yawed -pi/4 about the flange
  * Limits: Franka datasheet (positions; torques 87 N·m j1-j4, 12 N·m j5-j7).
  * Link masses: published dynamic identification (4.97, 0.646, 3.23, 3.59, 1.23, 1.67, 0.74;
    hand 0.73 kg). Centres of mass and inertias are this file's own approximations (cylinders
    along each link), not identified values.

  MuJoCo 2.2.2: Euler integrator (no implicitfast before 2.3.3), timestep 0.002 s, so a 20 Hz
  tick is exactly 25 substeps and a 500 Hz tick exactly 1.

  Gravity compensation is the controller's job (qfrc_bias in the OSC / joint PD torque); the
  model has no gravcomp and only modest joint damping / armature.

  Contact model: only the hand, the fingers, the object, the table and the floor collide
  (contype/conaffinity bits: 1 = static world, 2 = object, 4 = gripper). The arm links and the
  base are visual only, so contacts per step stay few and bounded.
-->
<mujoco model="panda_mobile">
  <compiler angle="radian"/>

  <option timestep="0.002" integrator="Euler" cone="elliptic" impratio="10" gravity="0 0 -9.81"/>

  <!--
    Contact budget (MuJoCo 2.2 preallocates mjData for it; nothing grows while stepping):
    worst case in the pick scene is ~8 object-table, 2 x 4 finger-handle, a few palm/post
    and floor contacts, i.e. well under 64. Each elliptic condim-4 contact is 4 constraint
    rows (+ up to 9 joint-limit rows), so njmax 512 is ample. If a pathological scene ever
    exceeds it, MuJoCo drops the extra contacts with mjWARN_CONTACTFULL instead of
    allocating, which keeps one tick's cost bounded.
  -->
  <size nconmax="64" njmax="512" nstack="200000"/>

  <default>
    <joint damping="0" armature="0"/>
    <geom contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1"/>
    <default class="arm">
      <joint damping="0.5" armature="0.1" limited="true"/>
      <motor ctrllimited="true"/>
    </default>
    <default class="gripper_collision">
      <geom contype="4" conaffinity="3" group="3" condim="4" friction="1.5 0.01 0.0005"
            solref="0.01 1" solimp="0.95 0.99 0.001" rgba="0.2 0.2 0.2 1"/>
    </default>
    <default class="object_collision">
      <geom contype="2" conaffinity="5" group="3" condim="4" friction="1.5 0.01 0.0005"
            solref="0.01 1" solimp="0.95 0.99 0.001"/>
    </default>
    <default class="static_collision">
      <geom contype="1" conaffinity="6" group="3" condim="3" friction="1 0.005 0.0001"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" class="static_collision" type="plane" size="5 5 0.1" rgba="0.8 0.8 0.8 1"/>

    <!-- Planar base: x slide, y slide (world axes), yaw hinge; velocity actuated. -->
    <body name="base_link" pos="0 0 0">
      <joint name="base_x" type="slide" axis="1 0 0" limited="false" damping="0"/>
      <joint name="base_y" type="slide" axis="0 1 0" limited="false" damping="0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1" limited="false" damping="0"/>
      <geom name="base_chassis" type="box" size="0.25 0.22 0.2" pos="0 0 0.2" mass="30"
            rgba="0.3 0.3 0.3 1"/>
      <!-- Base cameras (named as robosuite's PandaOmron): they move with the base and look at the
           workspace ahead of it. -->
      <camera name="robot0_agentview_left" pos="-0.3 0.45 1.3" fovy="60"
              xyaxes="-0.3511 -0.9363 0 0.4488 -0.1683 0.8776"/>
      <camera name="robot0_agentview_right" pos="-0.3 -0.45 1.3" fovy="60"
              xyaxes="0.3511 -0.9363 0 0.4488 0.1683 0.8776"/>

      <!-- Arm mount: panda_link0 on top of the chassis, 0.1 m ahead of the base centre. -->
      <body name="panda_link0" pos="0.1 0 0.4">
        <geom type="cylinder" size="0.06 0.04" pos="0 0 0.04" mass="0.63"/>

        <body name="panda_link1" pos="0 0 0.333">
          <inertial pos="0 0 -0.07" mass="4.97" diaginertia="0.021 0.021 0.0089"/>
          <joint name="panda_joint1" class="arm" axis="0 0 1" range="-2.8973 2.8973"/>
          <geom type="capsule" fromto="0 0 -0.19 0 0 0" size="0.06"/>

          <body name="panda_link2" quat="1 -1 0 0">
            <inertial pos="0 -0.08 0" mass="0.646" diaginertia="0.00196 0.00116 0.00196"/>
            <joint name="panda_joint2" class="arm" axis="0 0 1" range="-1.7628 1.7628"/>
            <geom type="capsule" fromto="0 0 0 0 -0.2 0" size="0.06"/>

            <body name="panda_link3" pos="0 -0.316 0" quat="1 1 0 0">
              <inertial pos="0.03 0.02 -0.06" mass="3.23" diaginertia="0.009 0.009 0.0058"/>
              <joint name="panda_joint3" class="arm" axis="0 0 1" range="-2.8973 2.8973"/>
              <geom type="capsule" fromto="0 0 -0.12 0 0 0" size="0.055"/>
              <geom type="capsule" fromto="0 0 0 0.0825 0 0" size="0.05"/>

              <body name="panda_link4" pos="0.0825 0 0" quat="1 1 0 0">
                <inertial pos="-0.04 0.1 0" mass="3.59" diaginertia="0.0152 0.0065 0.0152"/>
                <joint name="panda_joint4" class="arm" axis="0 0 1" range="-3.0718 -0.0698"/>
                <geom type="capsule" fromto="0 0 0 -0.0825 0.1 0" size="0.055"/>

                <body name="panda_link5" pos="-0.0825 0.384 0" quat="1 -1 0 0">
                  <inertial pos="0 0.03 -0.08" mass="1.23" diaginertia="0.0075 0.0075 0.0011"/>
                  <joint name="panda_joint5" class="arm" axis="0 0 1" range="-2.8973 2.8973"/>
                  <geom type="capsule" fromto="0 0 -0.26 0 0 0" size="0.05"/>

                  <body name="panda_link6" quat="1 1 0 0">
                    <inertial pos="0.05 0 0" mass="1.67" diaginertia="0.003 0.0035 0.0035"/>
                    <joint name="panda_joint6" class="arm" axis="0 0 1" range="-0.0175 3.7525"/>
                    <geom type="capsule" fromto="0 0 0 0.088 0 0" size="0.045"/>

                    <body name="panda_link7" pos="0.088 0 0" quat="1 1 0 0">
                      <inertial pos="0.01 0 0.06" mass="0.74" diaginertia="0.0013 0.0013 0.00067"/>
                      <joint name="panda_joint7" class="arm" axis="0 0 1" range="-2.8973 2.8973"/>
                      <geom type="cylinder" fromto="0 0 0 0 0 0.107" size="0.04"/>

                      <!-- Franka Hand on the flange; its y axis is the finger travel direction. -->
                      <body name="panda_hand" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834">
                        <inertial pos="0 0 0.04" mass="0.73" diaginertia="0.0027 0.0003 0.0025"/>
                        <geom name="hand_palm" class="gripper_collision" type="box"
                              size="0.02 0.1 0.025" pos="0 0 0.0334"/>
                        <!-- Grasp point (TCP): 0.1034 m from the flange, between the pads. -->
                        <site name="grip_site" pos="0 0 0.1034" size="0.005" rgba="1 0 0 1"/>
                        <!-- Wrist camera: robosuite 1.5.2 PandaOmron's eye_in_hand (robots/panda/
                             robot.xml): 0.05 m along the hand's x from its right_hand frame, which
                             sits 0.1065 m from the flange (this hand 0.107), looking along the
                             fingers, fovy 75. -->
                        <camera name="robot0_eye_in_hand" pos="0.05 0 -0.0005" quat="0 0.707108 0.707108 0"
                                fovy="75"/>

                        <body name="panda_leftfinger" pos="0 0 0.0584">
                          <inertial pos="0 0.01 0.03" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                          <joint name="panda_finger_joint1" type="slide" axis="0 1 0"
                                 limited="true" range="0 0.04" damping="60" armature="0.05"/>
                          <geom name="left_pad" class="gripper_collision" type="box"
                                size="0.01 0.008 0.027" pos="0 0.008 0.027"/>
                        </body>
                        <body name="panda_rightfinger" pos="0 0 0.0584">
                          <inertial pos="0 -0.01 0.03" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                          <joint name="panda_finger_joint2" type="slide" axis="0 -1 0"
                                 limited="true" range="0 0.04" damping="60" armature="0.05"/>
                          <geom name="right_pad" class="gripper_collision" type="box"
                                size="0.01 0.008 0.027" pos="0 -0.008 0.027"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <!-- Table: top surface at z = 0.55 m, front edge at x = 0.70 m. -->
    <body name="table" pos="0.95 0 0">
      <geom name="table_top" class="static_collision" type="box" size="0.25 0.4 0.02" pos="0 0 0.53"
            rgba="0.6 0.45 0.3 1"/>
      <geom type="box" size="0.02 0.02 0.255" pos="0.22 0.37 0.255"/>
      <geom type="box" size="0.02 0.02 0.255" pos="-0.22 0.37 0.255"/>
      <geom type="box" size="0.02 0.02 0.255" pos="0.22 -0.37 0.255"/>
      <geom type="box" size="0.02 0.02 0.255" pos="-0.22 -0.37 0.255"/>
    </body>

    <!--
      Kettle stand-in: a 0.12 x 0.12 x 0.10 m box body (0.25 kg) with a handle arch on top:
      two posts at x = +-0.06 and a bar along x (0.14 m long, 0.02 x 0.02 m section, centre
      0.12 m above the table: world (0.95, 0, 0.72)). The open hand (0.08 m) closes across the
      bar from above, fingers along world y.
    -->
    <body name="kettle" pos="0.95 0 0.60">
      <freejoint name="kettle_free"/>
      <geom name="kettle_body" class="object_collision" type="box" size="0.06 0.06 0.05" mass="0.25"
            rgba="0.7 0.1 0.1 1"/>
      <geom name="kettle_post_a" class="object_collision" type="box" size="0.008 0.008 0.03"
            pos="0.06 0 0.08" mass="0.01" rgba="0.2 0.2 0.7 1"/>
      <geom name="kettle_post_b" class="object_collision" type="box" size="0.008 0.008 0.03"
            pos="-0.06 0 0.08" mass="0.01" rgba="0.2 0.2 0.7 1"/>
      <geom name="kettle_handle" class="object_collision" type="box" size="0.07 0.01 0.01"
            pos="0 0 0.12" mass="0.02" rgba="0.2 0.2 0.7 1"/>
      <site name="kettle_handle_site" pos="0 0 0.12" size="0.005"/>
    </body>

  </worldbody>

  <!-- Opening (distance between the pads) = finger1 + finger2: the wire joint panda_gripper. -->
  <tendon>
    <fixed name="panda_gripper">
      <joint joint="panda_finger_joint1" coef="1"/>
      <joint joint="panda_finger_joint2" coef="1"/>
    </fixed>
  </tendon>

  <actuator>
    <!-- Base: velocity servos on the world-frame slides and the yaw hinge. The yaw gain is what
         keeps the base inside its velocity limit while joint1 reacts on it with up to 87 N·m:
         at kv 300 a base turning at its cap was pushed to 1.04x the 1.5 rad/s limit; 1000 keeps
         kv dt / I (I >= ~2 kg·m² with the arm) well under Euler's stability bound of 2. -->
    <velocity name="base_x_vel" joint="base_x" kv="1500" forcelimited="true" forcerange="-1500 1500"/>
    <velocity name="base_y_vel" joint="base_y" kv="1500" forcelimited="true" forcerange="-1500 1500"/>
    <velocity name="base_yaw_vel" joint="base_yaw" kv="1000" forcelimited="true" forcerange="-500 500"/>
    <!-- Arm: torque motors, ctrlrange = the Panda's torque limits [N·m]. -->
    <motor name="panda_joint1_motor" class="arm" joint="panda_joint1" ctrlrange="-87 87"/>
    <motor name="panda_joint2_motor" class="arm" joint="panda_joint2" ctrlrange="-87 87"/>
    <motor name="panda_joint3_motor" class="arm" joint="panda_joint3" ctrlrange="-87 87"/>
    <motor name="panda_joint4_motor" class="arm" joint="panda_joint4" ctrlrange="-87 87"/>
    <motor name="panda_joint5_motor" class="arm" joint="panda_joint5" ctrlrange="-12 12"/>
    <motor name="panda_joint6_motor" class="arm" joint="panda_joint6" ctrlrange="-12 12"/>
    <motor name="panda_joint7_motor" class="arm" joint="panda_joint7" ctrlrange="-12 12"/>
    <!-- Fingers: position servos [m], force limited to the hand's ~70 N continuous grasp. -->
    <position name="panda_finger1_pos" joint="panda_finger_joint1" kp="2000" ctrllimited="true"
              ctrlrange="0 0.04" forcelimited="true" forcerange="-70 70"/>
    <position name="panda_finger2_pos" joint="panda_finger_joint2" kp="2000" ctrllimited="true"
              ctrlrange="0 0.04" forcelimited="true" forcerange="-70 70"/>
  </actuator>

  <!--
    home: base at the origin facing +x, arm in Franka's "ready" pose
    [0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4], hand open; the kettle resting on the table.
    qpos order follows body order: base_x base_y base_yaw, panda_joint1..7, the two fingers,
    then the kettle's free joint (x y z qw qx qy qz).
  -->
  <keyframe>
    <key name="home"
         qpos="0 0 0
               0 -0.785398163 0 -2.35619449 0 1.570796327 0.785398163
               0.04 0.04
               0.95 0 0.60 1 0 0 0"
         ctrl="0 0 0 0 0 0 0 0 0 0 0.04 0.04"/>
  </keyframe>
</mujoco>
