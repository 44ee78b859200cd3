<?xml version="1.0"?>
<!--
  The two-link planar arm of "Application of PID Controller and Nonlinear Sliding Mode Control on
  Two Link Robotic Manipulator" (Table 1): point masses m1 = m2 = 0.5 kg at the distal ends of
  links of length l1 = 1.0 m and l2 = 0.8 m, moving in the vertical x-z plane.

  Convention: q = 0 puts both links horizontal along +x; positive angles raise the arm against
  gravity (counterclockwise seen with x to the right and z up, i.e. rotation about -y); joint 2's
  angle is relative to link 1. Gravity is not part of URDF: pinarm.load_arm(gravity=...) sets it.

  The masses are exact point masses (zero inertia tensor at the mass), as in the paper's model, so
  that the closed-form Euler-Lagrange model holds exactly. The link `ee` is a massless frame at the
  tip of link 2 (the end effector), attached by a fixed joint.
-->
<robot name="two_link">
  <material name="steel"><color rgba="0.55 0.57 0.60 1.0"/></material>
  <material name="blue"><color rgba="0.20 0.45 0.80 1.0"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.15 1.0"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.18 1.0"/></material>

  <link name="base">
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.24 0.24 0.12"/></geometry>
      <material name="steel"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.12"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="50.0" velocity="10.0"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="1.0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="1.0"/></geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin xyz="1.0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="50.0" velocity="10.0"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.8 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.4 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.8"/></geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin xyz="0.8 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="ee_joint" type="fixed">
    <parent link="link2"/>
    <child link="ee"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
  </joint>

  <link name="ee"/>
</robot>
