<?xml version="1.0"?>
<!-- Rh-1 humanoid (UC3M Roboticslab), estimated model. See docs/model.md.
     Paper data: 1.35 m, 50 kg, 21 DOF (Table I). All lengths, masses, inertias,
     limits and efforts are estimates. SI units; x forward, y left, z up.
     Home (all joints 0): upright, straight legs, arms hanging, pelvis at z = 0.72 m.
     Sign conventions: positive pitch (about +y) tilts the distal segment so that a
     downward-pointing segment swings backward: knee_pitch > 0 = knee flexion,
     hip_pitch < 0 = hip flexion (thigh forward), ankle_pitch > 0 = toes down,
     elbow_pitch < 0 = elbow flexion, shoulder_pitch < 0 = arm raised forward.
     Positive roll (about +x) moves a downward-pointing segment to +y (left). -->
<robot name="rh1">
  <material name="aluminium"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="cover"><color rgba="0.95 0.95 0.95 1"/></material>
  <material name="dark"><color rgba="0.2 0.2 0.25 1"/></material>
  <link name="pelvis">
    <inertial>
      <origin xyz="-0.01 0 0.01" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.0478333" ixy="0" ixz="-0.002" iyy="0.0233333" iyz="0" izz="0.0543667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.16 0.26 0.12"/></geometry>
      <material name="cover"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.16 0.26 0.12"/></geometry>
    </collision>
  </link>

  <link name="torso">
    <inertial>
      <origin xyz="-0.015 0 0.15" rpy="0 0.1 0"/>
      <mass value="13.3"/>
      <inertia ixx="0.203047" ixy="0" ixz="0" iyy="0.172457" iyz="0" izz="0.119257"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 0.17" rpy="0 0 0"/>
      <geometry><box size="0.2 0.26 0.34"/></geometry>
      <material name="cover"/>
    </visual>
    <collision>
      <origin xyz="-0.01 0 0.17" rpy="0 0 0"/>
      <geometry><box size="0.2 0.26 0.34"/></geometry>
    </collision>
  </link>
  <joint name="waist_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="60" velocity="3"/>
  </joint>

  <link name="l_shoulder">
    <inertial>
      <origin xyz="0 0.01 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000466667" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.000466667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="l_shoulder"/>
    <origin xyz="0 0.175 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="0.9" effort="40" velocity="5"/>
  </joint>

  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00827187" ixy="0" ixz="0.0005" iyy="0.00827187" iyz="0.0002" izz="0.00091875"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.25"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="2.6" effort="40" velocity="5"/>
  </joint>

  <link name="l_forearm">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00425833" ixy="0" ixz="0" iyy="0.00425833" iyz="0" izz="0.00045"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
    </collision>
  </link>
  <joint name="l_elbow_pitch" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_forearm"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4" upper="0" effort="30" velocity="5"/>
  </joint>

  <link name="l_hand">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000363333" ixy="0" ixz="0" iyy="0.000546667" iyz="0" izz="0.000243333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.08 0.03 0.1"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.08 0.03 0.1"/></geometry>
    </collision>
  </link>
  <joint name="l_wrist_roll" type="revolute">
    <parent link="l_forearm"/>
    <child link="l_hand"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="20" velocity="6"/>
  </joint>

  <link name="l_hand_tip">
  </link>
  <joint name="l_hand_tip_joint" type="fixed">
    <parent link="l_hand"/>
    <child link="l_hand_tip"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
  </joint>

  <link name="r_shoulder">
    <inertial>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000466667" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.000466667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="r_shoulder"/>
    <origin xyz="0 -0.175 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="0.9" effort="40" velocity="5"/>
  </joint>

  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00827187" ixy="0" ixz="0.0005" iyy="0.00827187" iyz="-0.0002" izz="0.00091875"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.25"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.6" upper="0.3" effort="40" velocity="5"/>
  </joint>

  <link name="r_forearm">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00425833" ixy="0" ixz="0" iyy="0.00425833" iyz="0" izz="0.00045"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
    </collision>
  </link>
  <joint name="r_elbow_pitch" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_forearm"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4" upper="0" effort="30" velocity="5"/>
  </joint>

  <link name="r_hand">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000363333" ixy="0" ixz="0" iyy="0.000546667" iyz="0" izz="0.000243333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.08 0.03 0.1"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.08 0.03 0.1"/></geometry>
    </collision>
  </link>
  <joint name="r_wrist_roll" type="revolute">
    <parent link="r_forearm"/>
    <child link="r_hand"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="20" velocity="6"/>
  </joint>

  <link name="r_hand_tip">
  </link>
  <joint name="r_hand_tip_joint" type="fixed">
    <parent link="r_hand"/>
    <child link="r_hand_tip"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
  </joint>

  <link name="head">
    <inertial>
      <origin xyz="0.01 0 0.07" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
      <material name="cover"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>
  <joint name="head_joint" type="fixed">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0 0 0.36" rpy="0 0 0"/>
  </joint>

  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="-0.01 0 0.015" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.000493333" ixy="0" ixz="0.0001" iyy="0.000833333" iyz="0" izz="0.000993333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.1 0.07 0.05"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.1 0.07 0.05"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.09 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="60" velocity="4"/>
  </joint>

  <link name="l_hip_roll_link">
    <inertial>
      <origin xyz="0 -0.005 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00106667" ixy="0" ixz="0" iyy="0.00106667" iyz="0" izz="0.00106667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.08"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.08"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.8" effort="120" velocity="4"/>
  </joint>

  <link name="l_thigh">
    <inertial>
      <origin xyz="0.005 0 -0.13" rpy="0 -0.05 0"/>
      <mass value="4"/>
      <inertia ixx="0.033025" ixy="0" ixz="0" iyy="0.033025" iyz="0" izz="0.00605"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.3"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="0.5" effort="150" velocity="4"/>
  </joint>

  <link name="l_shank">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="2.8"/>
      <inertia ixx="0.0224175" ixy="0" ixz="0.0004" iyy="0.0224175" iyz="0" izz="0.002835"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.3"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="l_knee_pitch" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.4" effort="150" velocity="4"/>
  </joint>

  <link name="l_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000203333" ixy="0" ixz="0" iyy="0.000203333" iyz="0" izz="0.00024"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.05"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.05"/></geometry>
    </collision>
  </link>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shank"/>
    <child link="l_ankle_link"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.9" effort="100" velocity="4"/>
  </joint>

  <link name="l_foot">
    <inertial>
      <origin xyz="0.02 0 -0.045" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00185" ixy="0" ixz="0.0003" iyy="0.005" iyz="0" izz="0.00653"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.22 0.13 0.04"/></geometry>
      <material name="cover"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.22 0.13 0.04"/></geometry>
    </collision>
  </link>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="80" velocity="4"/>
  </joint>

  <link name="l_sole">
  </link>
  <joint name="l_sole_joint" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0.03 0 -0.07" rpy="0 0 0"/>
  </joint>

  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="-0.01 0 0.015" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.000493333" ixy="0" ixz="0.0001" iyy="0.000833333" iyz="0" izz="0.000993333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.1 0.07 0.05"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.1 0.07 0.05"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.09 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="60" velocity="4"/>
  </joint>

  <link name="r_hip_roll_link">
    <inertial>
      <origin xyz="0 0.005 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00106667" ixy="0" ixz="0" iyy="0.00106667" iyz="0" izz="0.00106667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.08"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.08"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.4" effort="120" velocity="4"/>
  </joint>

  <link name="r_thigh">
    <inertial>
      <origin xyz="0.005 0 -0.13" rpy="0 -0.05 0"/>
      <mass value="4"/>
      <inertia ixx="0.033025" ixy="0" ixz="0" iyy="0.033025" iyz="0" izz="0.00605"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.3"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="0.5" effort="150" velocity="4"/>
  </joint>

  <link name="r_shank">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="2.8"/>
      <inertia ixx="0.0224175" ixy="0" ixz="0.0004" iyy="0.0224175" iyz="0" izz="0.002835"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.3"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="r_knee_pitch" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.4" effort="150" velocity="4"/>
  </joint>

  <link name="r_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000203333" ixy="0" ixz="0" iyy="0.000203333" iyz="0" izz="0.00024"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.05"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.05"/></geometry>
    </collision>
  </link>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shank"/>
    <child link="r_ankle_link"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.9" effort="100" velocity="4"/>
  </joint>

  <link name="r_foot">
    <inertial>
      <origin xyz="0.02 0 -0.045" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00185" ixy="0" ixz="0.0003" iyy="0.005" iyz="0" izz="0.00653"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.22 0.13 0.04"/></geometry>
      <material name="cover"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.22 0.13 0.04"/></geometry>
    </collision>
  </link>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="80" velocity="4"/>
  </joint>

  <link name="r_sole">
  </link>
  <joint name="r_sole_joint" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0.03 0 -0.07" rpy="0 0 0"/>
  </joint>
</robot>
