<?xml version="1.0" encoding="utf-8"?>
<!--
  Franka Emika Panda with the Franka Hand, written for throwkit from the project fact sheet
  (/work/shared/facts/robot_object_facts.md). No meshes: collision geometry is primitives only.

  Sources (as in the fact sheet):
    [FD]  Franka docs, "Robot and interface specifications" (modified-DH table, joint limits)
    [FR]  github.com/frankaemika/franka_ros franka_description (hand frame, TCP, finger joints,
          inertial.yaml, self-collision capsules)
    [GAZ] Gaz et al., RA-L 4(4):4147-4154, 2019, Tables VIII/IX (link 1-7 inertial parameters)

  Kinematics: Franka's own URDF convention, link frame i == modified-DH (Craig) frame i.
  Modified DH: T(i-1 -> i) = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i), so the
  joint origin is rpy = (alpha, 0, 0), xyz = RotX(alpha) * (a, 0, d) = (a, -d sin(alpha), d cos(alpha)),
  and the joint rotates about its local z. Table rows [FD] (a, d, alpha):
    J1 (0, 0.333, 0)        J2 (0, 0, -pi/2)      J3 (0, 0.316, pi/2)   J4 (0.0825, 0, pi/2)
    J5 (-0.0825, 0.384, -pi/2)  J6 (0, 0, pi/2)   J7 (0.088, 0, pi/2)   flange (0, 0.107, 0)

  Inertias: [GAZ] identified values, CoM and inertia about the CoM in link (DH) axes; identical to
  [FR] inertial.yaml. c1z is not identifiable in [GAZ] ("don't care"); we pick c1z = -0.04762 as
  [FR] inertial.yaml does. link0, hand and fingers from [FR] inertial.yaml.

  Collision: [FR] self-collision capsules (safety_distance 0), each written as one cylinder (along
  the capsule axis, length L) plus two spheres at +-L/2, because URDF has no capsule and MuJoCo's
  URDF import rejects <capsule>. Finger geometry is not modelled (the hand's second capsule covers
  the finger region).

  Frames: panda_link8 = flange (d = 0.107 along link-7 z); panda_hand = flange rotated -pi/4 about
  z [FR rpy_ee]; panda_tcp = panda_hand z +0.1034 [FR tcp_xyz], between the finger pads; this is
  the release (tool) frame.

  Joint damping/friction are deliberately absent (rigid-body model only; friction after [GAZ]
  Table I is not part of this file).
-->
<robot name="panda">

  <!-- ===== link0: arm base (URDF root) ===== -->
  <link name="panda_link0">
    <!-- [FR] inertial.yaml link0 -->
    <inertial>
      <origin xyz="-0.041018 -0.00014 0.049974" rpy="0 0 0"/>
      <mass value="0.629769"/>
      <inertia ixx="0.00315" ixy="8.2904e-07" ixz="0.00015" iyy="0.00388" iyz="8.2299e-06" izz="0.004285"/>
    </inertial>
    <!-- [FR] capsule: axis x, centre (-0.075, 0, 0.06), r 0.06, L 0.03 -->
    <collision name="link0_capsule_cyl"><origin xyz="-0.075 0 0.06" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.06" length="0.03"/></geometry></collision>
    <collision name="link0_capsule_s1"><origin xyz="-0.06 0 0.06" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision name="link0_capsule_s2"><origin xyz="-0.09 0 0.06" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>

  <!-- ===== joint 1: [FD] a=0, d=0.333, alpha=0 ===== -->
  <joint name="panda_joint1" type="revolute">
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <axis xyz="0 0 1"/>
    <!-- [FD]: q in [-2.8973, 2.8973], qd_max 2.175 rad/s, tau_max 87 Nm -->
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link1">
    <!-- [GAZ] link 1; c1z = -0.04762 as in [FR] inertial.yaml (not identifiable in [GAZ]) -->
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.000139" ixz="0.006772" iyy="0.70661" iyz="0.019169" izz="0.009117"/>
    </inertial>
    <!-- [FR] capsule: axis z, centre (0, 0, -0.1915), r 0.06, L 0.283 -->
    <collision name="link1_capsule_cyl"><origin xyz="0 0 -0.1915" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.283"/></geometry></collision>
    <collision name="link1_capsule_s1"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision name="link1_capsule_s2"><origin xyz="0 0 -0.333" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>

  <!-- ===== joint 2: [FD] a=0, d=0, alpha=-pi/2 ===== -->
  <joint name="panda_joint2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <axis xyz="0 0 1"/>
    <!-- [FD]: q in [-1.7628, 1.7628], qd_max 2.175, tau_max 87 -->
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link2">
    <!-- [GAZ] link 2 -->
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.007962" ixy="-0.003925" ixz="0.010254" iyy="0.02811" iyz="0.000704" izz="0.025995"/>
    </inertial>
    <!-- [FR] capsule: axis z, centre (0, 0, 0), r 0.06, L 0.12 -->
    <collision name="link2_capsule_cyl"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <collision name="link2_capsule_s1"><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision name="link2_capsule_s2"><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>

  <!-- ===== joint 3: [FD] a=0, d=0.316, alpha=pi/2 -> xyz (0, -0.316, 0) ===== -->
  <joint name="panda_joint3" type="revolute">
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <axis xyz="0 0 1"/>
    <!-- [FD]: q in [-2.8973, 2.8973], qd_max 2.175, tau_max 87 -->
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link3">
    <!-- [GAZ] link 3 -->
    <inertial>
      <origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.037242" ixy="-0.004761" ixz="-0.011396" iyy="0.036155" iyz="-0.012805" izz="0.01083"/>
    </inertial>
    <!-- [FR] capsule: axis z, centre (0, 0, -0.145), r 0.06, L 0.15 -->
    <collision name="link3_capsule_cyl"><origin xyz="0 0 -0.145" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.15"/></geometry></collision>
    <collision name="link3_capsule_s1"><origin xyz="0 0 -0.07" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision name="link3_capsule_s2"><origin xyz="0 0 -0.22" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>

  <!-- ===== joint 4: [FD] a=0.0825, d=0, alpha=pi/2 ===== -->
  <joint name="panda_joint4" type="revolute">
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <axis xyz="0 0 1"/>
    <!-- [FD]: q in [-3.0718, -0.0698], qd_max 2.175, tau_max 87 -->
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link4">
    <!-- [GAZ] link 4 -->
    <inertial>
      <origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.025853" ixy="0.007796" ixz="-0.001332" iyy="0.019552" iyz="0.008641" izz="0.028323"/>
    </inertial>
    <!-- [FR] capsule: axis z, centre (0, 0, 0), r 0.06, L 0.12 -->
    <collision name="link4_capsule_cyl"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <collision name="link4_capsule_s1"><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision name="link4_capsule_s2"><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>

  <!-- ===== joint 5: [FD] a=-0.0825, d=0.384, alpha=-pi/2 -> xyz (-0.0825, 0.384, 0) ===== -->
  <joint name="panda_joint5" type="revolute">
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <axis xyz="0 0 1"/>
  