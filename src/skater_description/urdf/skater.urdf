<?xml version="1.0"?>
<!--
  The LYMPH "planar skater" rig of Walsh & Sastry, UCB/ERL M91/35 (1991), section 4.1.
  Single source of truth for the rig's physical parameters; see doc/model.md for every
  assumption that the memo does not state (shapes and sizes of the parts).

  Memo data used here: brass weight 253 g each, arm without weight 60 g each, motor 203 g each
  (on the middle body at the arm pivots), middle body without motors 115 g; free joint to arm
  pivot 12.5 cm; arm pivot to the weight's centre of mass 16.2 cm; arm stops at 0.848 rad and
  5.370 rad measured from the (unreachable) fully folded home configuration.

  Joint angles are exactly the memo's shape and fibre coordinates (Prop. 2, eq. 2.5):
    free_joint = psi3 = theta2    (middle body heading, undriven, measured by the optical encoder)
    arm1_joint = psi1 = theta1 - theta2  (arm 1, pivot at x = -0.125 m in the middle body frame)
    arm2_joint = psi2 = theta3 - theta2  (arm 2, pivot at x = +0.125 m)
  At psi = 0 each arm points inward along the body (fully folded home); all angles are
  counter-clockwise about +z.  Geometry: the plate, bars and motors are generated from the
  sizes in doc/model.md (solid-body formulas); z offsets do not enter the planar model.
-->
<robot name="skater">
  <material name="acrylic"><color rgba="0.75 0.85 0.95 0.9"/></material>
  <material name="motor"><color rgba="0.15 0.15 0.15 1.0"/></material>
  <material name="brass"><color rgba="0.85 0.65 0.15 1.0"/></material>
  <material name="arm"><color rgba="0.9 0.3 0.2 1.0"/></material>

  <link name="world"/>

  <!-- Undriven vertical pivot at the middle body's centre. friction = Coulomb torque [N m],
       damping = viscous [N m s/rad]: the simulator's "rig" mode defaults (see doc/model.md). -->
  <joint name="free_joint" type="continuous">
    <parent link="world"/>
    <child link="middle_body"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="2.0e-5" friction="4.0e-4"/>
  </joint>

  <!-- Middle body without motors: 115 g acrylic plate 0.3 x 0.06 x 0.006 m centred on the pivot. -->
  <link name="middle_body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.115"/>
      <inertia ixx="3.484500000e-05" ixy="0" ixz="0" iyy="8.628450000e-04" iyz="0" izz="8.970000000e-04"/>
    </inertial>
    <visual>
      <geometry><box size="0.3 0.06 0.006"/></geometry>
      <material name="acrylic"/>
    </visual>
    <collision>
      <geometry><box size="0.3 0.06 0.006"/></geometry>
    </collision>
  </link>

  <!-- Motor 1: 203 g Pittman-class DC servo, solid cylinder r = 0.0185 m, h = 0.06 m,
       stator fixed to the middle body, axis on the arm 1 pivot, hanging below the plate. -->
  <joint name="motor1_mount" type="fixed">
    <parent link="middle_body"/>
    <child link="motor1"/>
    <origin xyz="-0.125 0 -0.033" rpy="0 0 0"/>
  </joint>
  <link name="motor1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.203"/>
      <inertia ixx="7.826918750e-05" ixy="0" ixz="0" iyy="7.826918750e-05" iyz="0" izz="3.473837500e-05"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.0185" length="0.06"/></geometry>
      <material name="motor"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.0185" length="0.06"/></geometry>
    </collision>
  </link>

  <!-- Arm 1 = body 1 of the memo; joint angle psi1. At psi1 = 0 the arm points
       inward (home = fully folded, unreachable); stops at 0.848 and 5.370 rad. -->
  <joint name="arm1_joint" type="revolute">
    <parent link="middle_body"/>
    <child link="arm1"/>
    <origin xyz="-0.125 0 0.006" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.848" upper="5.370" effort="0.6" velocity="8.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- Arm without weight: 60 g acrylic bar 0.19 x 0.025 x 0.006 m from the pivot outward. -->
  <link name="arm1">
    <inertial>
      <origin xyz="0.095 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.305000000e-06" ixy="0" ixz="0" iyy="1.806800000e-04" iyz="0" izz="1.836250000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0.095 0 0" rpy="0 0 0"/>
      <geometry><box size="0.19 0.025 0.006"/></geometry>
      <material name="arm"/>
    </visual>
    <collision>
      <origin xyz="0.095 0 0" rpy="0 0 0"/>
      <geometry><box size="0.19 0.025 0.006"/></geometry>
    </collision>
  </link>
  <!-- Brass weight: 253 g solid cylinder r = 0.015 m, h = 0.042 m (brass, 8.5 g/cm^3),
       centre of mass 16.2 cm from the arm pivot. -->
  <joint name="arm1_weight_mount" type="fixed">
    <parent link="arm1"/>
    <child link="arm1_weight"/>
    <origin xyz="0.162 0 0.024" rpy="0 0 0"/>
  </joint>
  <link name="arm1_weight">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.253"/>
      <inertia ixx="5.142225000e-05" ixy="0" ixz="0" iyy="5.142225000e-05" iyz="0" izz="2.846250000e-05"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.015" length="0.042"/></geometry>
      <material name="brass"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.015" length="0.042"/></geometry>
    </collision>
  </link>

  <!-- Motor 2: 203 g Pittman-class DC servo, solid cylinder r = 0.0185 m, h = 0.06 m,
       stator fixed to the middle body, axis on the arm 2 pivot, hanging below the plate. -->
  <joint name="motor2_mount" type="fixed">
    <parent link="middle_body"/>
    <child link="motor2"/>
    <origin xyz="0.125 0 -0.033" rpy="0 0 0"/>
  </joint>
  <link name="motor2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.203"/>
      <inertia ixx="7.826918750e-05" ixy="0" ixz="0" iyy="7.826918750e-05" iyz="0" izz="3.473837500e-05"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.0185" length="0.06"/></geometry>
      <material name="motor"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.0185" length="0.06"/></geometry>
    </collision>
  </link>

  <!-- Arm 2 = body 3 of the memo; joint angle psi2. At psi2 = 0 the arm points
       inward (home = fully folded, unreachable); stops at 0.848 and 5.370 rad. -->
  <joint name="arm2_joint" type="revolute">
    <parent link="middle_body"/>
    <child link="arm2"/>
    <origin xyz="0.125 0 0.006" rpy="0 0 3.1415926535897931"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.848" upper="5.370" effort="0.6" velocity="8.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- Arm without weight: 60 g acrylic bar 0.19 x 0.025 x 0.006 m from the pivot outward. -->
  <link name="arm2">
    <inertial>
      <origin xyz="0.095 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.305000000e-06" ixy="0" ixz="0" iyy="1.806800000e-04" iyz="0" izz="1.836250000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0.095 0 0" rpy="0 0 0"/>
      <geometry><box size="0.19 0.025 0.006"/></geometry>
      <material name="arm"/>
    </visual>
    <collision>
      <origin xyz="0.095 0 0" rpy="0 0 0"/>
      <geometry><box size="0.19 0.025 0.006"/></geometry>
    </collision>
  </link>
  <!-- Brass weight: 253 g solid cylinder r = 0.015 m, h = 0.042 m (brass, 8.5 g/cm^3),
       centre of mass 16.2 cm from the arm pivot. -->
  <joint name="arm2_weight_mount" type="fixed">
    <parent link="arm2"/>
    <child link="arm2_weight"/>
    <origin xyz="0.162 0 0.024" rpy="0 0 0"/>
  </joint>
  <link name="arm2_weight">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.253"/>
      <inertia ixx="5.142225000e-05" ixy="0" ixz="0" iyy="5.142225000e-05" iyz="0" izz="2.846250000e-05"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.015" length="0.042"/></geometry>
      <material name="brass"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.015" length="0.042"/></geometry>
    </collision>
  </link>
</robot>
