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
    <origin xyz="2000 0 0.333" rpy="0 0 0"/>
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
    <!-- [FD]: q in [-2.8973, 2.8973], qd_max 2.61, tau_max 12 -->
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <link name="panda_link5">
    <!-- [GAZ] link 5 -->
    <inertial>
      <origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.035549" ixy="-0.002117" ixz="-0.004037" iyy="0.029474" iyz="0.000229" izz="0.008627"/>
    </inertial>
    <!-- [FR] capsule a: axis z, centre (0, 0, -0.26), r 0.06, L 0.10 -->
    <collision name="link5_capsule_a_cyl"><origin xyz="0 0 -0.26" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.10"/></geometry></collision>
    <collision name="link5_capsule_a_s1"><origin xyz="0 0 -0.21" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision name="link5_capsule_a_s2"><origin xyz="0 0 -0.31" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
    <!-- [FR] capsule b: axis z, centre (0, 0.08, -0.13), r 0.025, L 0.14 -->
    <collision name="link5_capsule_b_cyl"><origin xyz="0 0.08 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.025" length="0.14"/></geometry></collision>
    <collision name="link5_capsule_b_s1"><origin xyz="0 0.08 -0.06" rpy="0 0 0"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision name="link5_capsule_b_s2"><origin xyz="0 0.08 -0.20" rpy="0 0 0"/><geometry><sphere radius="0.025"/></geometry></collision>
  </link>

  <!-- ===== joint 6: [FD] a=0, d=0, alpha=pi/2 ===== -->
  <joint name="panda_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <axis xyz="0 0 1"/>
    <!-- [FD]: q in [-0.0175, 3.7525], qd_max 2.61, tau_max 12 -->
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
  </joint>
  <link name="panda_link6">
    <!-- [GAZ] link 6 -->
    <inertial>
      <origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.001964" ixy="0.000109" ixz="-0.001158" iyy="0.004354" iyz="0.000341" izz="0.005433"/>
    </inertial>
    <!-- [FR] capsule: axis z, centre (0, 0, -0.03), r 0.05, L 0.08 -->
    <collision name="link6_capsule_cyl"><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.08"/></geometry></collision>
    <collision name="link6_capsule_s1"><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    <collision name="link6_capsule_s2"><origin xyz="0 0 -0.07" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>

  <!-- ===== joint 7: [FD] a=0.088, d=0, alpha=pi/2 ===== -->
  <joint name="panda_joint7" type="revolute">
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <axis xyz="0 0 1"/>
    <!-- [FD]: q in [-2.8973, 2.8973], qd_max 2.61, tau_max 12 -->
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <link name="panda_link7">
    <!-- [GAZ] link 7 -->
    <inertial>
      <origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.012516" ixy="-0.000428" ixz="-0.001196" iyy="0.010027" iyz="-0.000741" izz="0.004815"/>
    </inertial>
    <!-- [FR] link7 capsules are given in the link frame rotated +pi/4 about z.
         a: axis z, centre (0, 0, 0.01), r 0.04, L 0.14 (unchanged by the z rotation) -->
    <collision name="link7_capsule_a_cyl"><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.14"/></geometry></collision>
    <collision name="link7_capsule_a_s1"><origin xyz="0 0 0.08" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
    <collision name="link7_capsule_a_s2"><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
    <!-- b: axis x', centre (0.06, 0, 0.082) in the rotated frame, r 0.03, L 0.01
         (calc) centre in link7 = (0.06 cos45, 0.06 sin45, 0.082); axis (cos45, sin45, 0) -->
    <collision name="link7_capsule_b_cyl"><origin xyz="0.0424264068712 0.0424264068712 0.082" rpy="0 1.5707963267948966 0.7853981633974483"/><geometry><cylinder radius="0.03" length="0.01"/></geometry></collision>
    <collision name="link7_capsule_b_s1"><origin xyz="0.0459619407771 0.0459619407771 0.082" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry></collision>
    <collision name="link7_capsule_b_s2"><origin xyz="0.0388908729653 0.0388908729653 0.082" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>

  <!-- ===== flange: [FD] d = 0.107 along link-7 z, theta = 0 ===== -->
  <joint name="panda_joint8" type="fixed">
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
  </joint>
  <link name="panda_link8"/>

  <!-- ===== Franka Hand: flange rotated -pi/4 about z [FR rpy_ee] ===== -->
  <joint name="panda_hand_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
  </joint>
  <link name="panda_hand">
    <!-- [FR] inertial.yaml hand: 0.73 kg, CoM (-0.01, 0, 0.03), I = diag(0.001, 0.0025, 0.0017) -->
    <inertial>
      <origin xyz="-0.01 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/>
    </inertial>
    <!-- [FR] capsule a: axis y, centre (0, 0, 0.04), r 0.04, L 0.10 -->
    <collision name="hand_capsule_a_cyl"><origin xyz="0 0 0.04" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.10"/></geometry></collision>
    <collision name="hand_capsule_a_s1"><origin xyz="0 0.05 0.04" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
    <collision name="hand_capsule_a_s2"><origin xyz="0 -0.05 0.04" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
    <!-- [FR] capsule b: axis y, centre (0, 0, 0.10), r 0.02, L 0.10 -->
    <collision name="hand_capsule_b_cyl"><origin xyz="0 0 0.10" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.02" length="0.10"/></geometry></collision>
    <collision name="hand_capsule_b_s1"><origin xyz="0 0.05 0.10" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry></collision>
    <collision name="hand_capsule_b_s2"><origin xyz="0 -0.05 0.10" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry></collision>
  </link>

  <!-- ===== TCP (release / tool frame): hand z +0.1034 [FR tcp_xyz] ===== -->
  <joint name="panda_tcp_joint" type="fixed">
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
    <parent link="panda_hand"/>
    <child link="panda_tcp"/>
  </joint>
  <link name="panda_tcp"/>

  <!-- ===== fingers [FR] franka_hand.xacro: at hand z +0.0584, travel 0..0.04, 0.2 m/s, effort 100.
       throwkit treats them as fixed at their lower limit (closed) for kinematics and dynamics. ===== -->
  <joint name="panda_finger_joint1" type="prismatic">
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.04" velocity="0.2" effort="100"/>
  </joint>
  <link name="panda_leftfinger">
    <!-- [FR] inertial.yaml leftfinger: 0.015 kg, I = diag(2.375e-6, 2.375e-6, 7.5e-7) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
  </link>
  <joint name="panda_finger_joint2" type="prismatic">
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.04" velocity="0.2" effort="100"/>
  </joint>
  <link name="panda_rightfinger">
    <!-- [FR] inertial.yaml rightfinger (same as left) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
  </link>
</robot>
