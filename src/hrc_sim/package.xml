<?xml version="1.0"?>
<package format="2">
  <name>hrc_sim</name>
  <version>0.1.0</version>
  <description>pybullet simulator of the UR5, the table, the objects and the replayed person for the demo.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bi_msgs</exec_depend>
  <exec_depend>bi_conversions</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>ur5_description</exec_depend>
  <exec_depend>bi_geometry</exec_depend>
  <exec_depend>bi_robot</exec_depend>
  <exec_depend>bi_person</exec_depend>  <!-- simulator.py: the person's capsules -->
  <exec_depend>bi_safety</exec_depend>  <!-- speed_scaling.py: the UR5 decelerations the monitor assumes -->
  <exec_depend>bi_tabletop</exec_depend>  <!-- layout.py: the tabletop layout -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>  <!-- simulator.py: the URDF outside the source tree -->
  <!-- pybullet: pip (requirements.txt), no rosdep key -->
  <test_depend>python3-pytest</test_depend>
  <exec_depend>robot_state_publisher</exec_depend>
</package>
