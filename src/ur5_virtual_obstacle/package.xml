<?xml version="1.0"?>
<package format="2">
  <name>ur5_virtual_obstacle</name>
  <version>0.1.0</version>
  <description>The virtual ellipsoid obstacle between the person's wrist and predicted target, its sphere decomposition and markers, and the robot's task-sequence adaptation.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bi_geometry</exec_depend>
  <exec_depend>bi_msgs</exec_depend>
  <exec_depend>bi_conversions</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>python3-pytest</test_depend>
  <!-- launch/replay.launch includes intent.launch and starts rviz; the rostest replays
       bi_intent_ros/data/mrl1_default -->
  <exec_depend>bi_intent_ros</exec_depend>
  <exec_depend>rviz</exec_depend>
</package>
