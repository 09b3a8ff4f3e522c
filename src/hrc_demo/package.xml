<?xml version="1.0"?>
<package format="2">
  <name>hrc_demo</name>
  <version>0.1.0</version>
  <description>The demo's robot executive (pick-and-place over the task sequence with planning, replanning, hold-and-retry), the episode recorder and report, and the hrc-bench policy comparison.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bi_cli</exec_depend>  <!-- the refusal to overwrite an output of its commands -->
  <exec_depend>bi_msgs</exec_depend>
  <exec_depend>bi_conversions</exec_depend>
  <exec_depend>bi_intent_ros</exec_depend>
  <exec_depend>ur5_virtual_obstacle</exec_depend>
  <exec_depend>chomp_lite</exec_depend>
  <exec_depend>hrc_sim</exec_depend>  <!-- bench.py only (hrc-bench runs the simulator); the executive does not -->
  <exec_depend>bi_safety</exec_depend>
  <exec_depend>bi_robot</exec_depend>
  <exec_depend>bi_geometry</exec_depend>
  <exec_depend>bi_tabletop</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rostest</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>  <!-- rviz_status.py -->
  <exec_depend>python3-rospkg</exec_depend>  <!-- nodes/headless_rviz -->
  <test_depend>python3-pytest</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>geometry_msgs</test_depend>
  <test_depend>rosgraph</test_depend>
</package>
