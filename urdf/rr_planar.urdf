<?xml version="1.0"?>
<!--
  Two-link planar (RR) arm of Lara-Molina, Koroishi, Cavalini & Steffen,
  "Robust H-infinity computed torque control of robot manipulators", Section 6, Table 1.

  * Links l1 = l2 = 0.25 m; identified masses m1 = 0.2504 kg, m2 = 0.2498 kg as point
    masses (zero rotational inertia about the COM) at the link tips. With these, the
    inverse mass matrix phi = M^-1 spans exactly Table 4 of the paper for 0 <= theta2 <= pi.
  * Joint friction from Table 1: viscous damping v_i [N m s/rad], Coulomb friction c_i [N m].
  * Both joints turn about their local +z axis; theta = 0 is the arm fully extended along
    the local +x axis. The fixed joint world -> base_link turns the arm plane upright
    (rpy = (pi/2, 0, 0)), so Pinocchio's standard gravity (-9.81 m/s^2 along world z)
    acts along the local -y axis of the arm plane, as in the paper's vertical-plane arm.
  * Table 1's standard deviations live beside this file in rr_planar.uncertainty.toml.
-->
<robot name="rr_planar">
  <material name="steel"><color rgba="0.55 0.58 0.62 1.0"/></material>
  <material name="blue"><color rgba="0.15 0.35 0.75 1.0"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.10 1.0"/></material>

  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
      <material name="steel"/>
    </visual>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="20.0" velocity="10.0"/>
    <dynamics damping="1.0034" friction="0.9785"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.2504"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.012" length="0.25"/></geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="20.0" velocity="10.0"/>
    <dynamics damping="1.0018" friction="0.9869"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.2498"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.010" length="0.25"/></geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="tip_joint" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
