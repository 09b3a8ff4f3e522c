<?xml version="1.0"?>
<!--
  UR5 with a simple two-finger parallel gripper, written by hand from the UR5's published
  kinematic parameters (DH: d1=0.089159, a2=-0.425, a3=-0.39225, d4=0.10915, d5=0.09465,
  d6=0.0823) in the frame convention of ros-industrial/universal_robot's ur_macro.xacro:
  link and joint names, zero pose (arm stretched along +x of base_link), axes and limits
  (position +-2 pi, elbow +-pi; 180 deg/s; 150 N m shoulder/elbow, 28 N m wrists).

  This file is the one source of the arm's kinematics: chomp_lite parses it for FK, Jacobians,
  FCL geometry and body spheres; hrc_sim loads it into pybullet (fixed base, no meshes).

  Collision geometry is primitives (cylinders, boxes) close to the real links' housings and
  tubes; visuals use the same primitives. Frames:
    base_link          REP-103 aligned robot base (x forward), on the mounting surface
    base_link_inertia  internal UR base (x backward), parent of the kinematic chain
    base               ROS-Industrial 'base' (UR controller base)
    flange, tool0      ROS-Industrial tool frames (tool0: z out of the flange)
    gripper_base_link  the gripper body, mounted on tool0
    gripper_left_finger_link / gripper_right_finger_link
                       fingers on prismatic joints gripper_left_finger_joint /
                       gripper_right_finger_joint: value = travel of each finger from the centre
                       line along its axis, 0 = closed (finger faces touch), 0.055 = fully open
    tcp                tool centre point between the fingertips, 0.145 m along tool0 z
-->
<robot name="ur5">
  <material name="ur_grey"><color rgba="0.75 0.75 0.78 1.0"/></material>
  <material name="ur_blue"><color rgba="0.35 0.55 0.85 1.0"/></material>
  <material name="ur_dark"><color rgba="0.2 0.2 0.22 1.0"/></material>

  <!-- ================= links ================= -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.00443" ixy="0" ixz="0" iyy="0.00443" iyz="0" izz="0.0072"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.043" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.086"/></geometry>
      <material name="ur_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.043" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.086"/></geometry>
    </collision>
  </link>

  <link name="base_link_inertia">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>

  <!-- shoulder: pan housing (vertical) and lift housing (along the lift axis, -y here) -->
  <link name="shoulder_link">
    <inertial>
      <mass value="3.7"/>
      <inertia ixx="0.01027" ixy="0" ixz="0" iyy="0.01027" iyz="0" izz="0.00666"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <visual>
      <origin xyz="0 -0.035 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.035 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
  </link>

  <!-- upper arm: shoulder-side joint housing and the tube, 0.13585 m along the lift axis (z) -->
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.136" rpy="0 1.5707963267948966 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.1339" ixy="0" ixz="0" iyy="0.1339" iyz="0" izz="0.0151"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1425" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.115"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <visual>
      <origin xyz="-0.2275 0 0.136" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.054" length="0.395"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1425" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.115"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.2275 0 0.136" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.054" length="0.395"/></geometry>
    </collision>
  </link>

  <!-- forearm: elbow housing (spans upper-arm plane to forearm plane) and the tube at z=0.0165 -->
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.196 0 0.0165" rpy="0 1.5707963267948966 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.0312" ixy="0" ixz="0" iyy="0.0312" iyz="0" izz="0.0041"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.056" length="0.2"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <visual>
      <origin xyz="-0.196 0 0.0165" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.042" length="0.39225"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.056" length="0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.196 0 0.0165" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.042" length="0.39225"/></geometry>
    </collision>
  </link>

  <link name="wrist_1_link">
    <inertial>
      <mass value="1.219"/>
      <inertia ixx="0.0021" ixy="0" ixz="0" iyy="0.0021" iyz="0" izz="0.0021"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.16"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.16"/></geometry>
    </collision>
  </link>

  <link name="wrist_2_link">
    <inertial>
      <mass value="1.219"/>
      <inertia ixx="0.0021" ixy="0" ixz="0" iyy="0.0021" iyz="0" izz="0.0021"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.13"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.13"/></geometry>
    </collision>
  </link>

  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.00013"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.045"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.045"/></geometry>
    </collision>
  </link>

  <link name="base">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <link name="flange">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <link name="tool0">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>

  <!-- gripper: coupling cylinder and palm box on tool0 (fingers open along tool0 y) -->
  <link name="gripper_base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0012"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.03"/></geometry>
      <material name="ur_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.05 0.15 0.06"/></geometry>
      <material name="ur_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.03"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.05 0.15 0.06"/></geometry>
    </collision>
  </link>

  <!-- finger link frame: on the inner face's centre line at the finger root; the finger
       extends 0.07 m along z and 0.012 m outward (away from the centre line) -->
  <link name="gripper_left_finger_link">
    <inertial>
      <origin xyz="0 0.006 0.035" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="2e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="2e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0.006 0.035" rpy="0 0 0"/>
      <geometry><box size="0.022 0.012 0.07"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0.006 0.035" rpy="0 0 0"/>
      <geometry><box size="0.022 0.012 0.07"/></geometry>
    </collision>
  </link>
  <link name="gripper_right_finger_link">
    <inertial>
      <origin xyz="0 -0.006 0.035" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="2e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="2e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.006 0.035" rpy="0 0 0"/>
      <geometry><box size="0.022 0.012 0.07"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.006 0.035" rpy="0 0 0"/>
      <geometry><box size="0.022 0.012 0.07"/></geometry>
    </collision>
  </link>

  <link name="tcp">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>

  <!-- ================= joints: main serial chain ================= -->
  <joint name="base_link-base_link_inertia" type="fixed">
    <parent link="base_link"/>
    <child link="base_link_inertia"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link_inertia"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0.10915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 -0.09465 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0.0823 0" rpy="1.5707963267948966 3.141592653589793 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>

  <!-- ROS-Industrial frames -->
  <joint name="base_link-base_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>
  <joint name="wrist_3-flange" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
  </joint>
  <joint name="flange-tool0" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
  </joint>

  <!-- gripper -->
  <joint name="tool0-gripper_base" type="fixed">
    <parent link="tool0"/>
    <child link="gripper_base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="gripper_left_finger_joint" type="prismatic">
    <parent link="gripper_base_link"/>
    <child link="gripper_left_finger_link"/>
    <origin xyz="0 0 0.09" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.055" effort="40.0" velocity="0.1"/>
  </joint>
  <joint name="gripper_right_finger_joint" type="prismatic">
    <parent link="gripper_base_link"/>
    <child link="gripper_right_finger_link"/>
    <origin xyz="0 0 0.09" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.055" effort="40.0" velocity="0.1"/>
  </joint>
  <joint name="tool0-tcp" type="fixed">
    <parent link="tool0"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.145" rpy="0 0 0"/>
  </joint>
</robot>
