<?xml version="1.0"?>
<package format="2">
  <name>bi_safety</name>
  <version>0.1.0</version>
  <description>Speed and separation monitoring after ISO/TS 15066 (research software, not a certified safety function): the separation distance S between the UR5's capsules and the person's, the protective separation distance S_p and its terms, the speed scale and the protective stop (plain Python), and the monitor node that publishes them.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bi_person</exec_depend>
  <exec_depend>bi_conversions</exec_depend>
  <exec_depend>bi_msgs</exec_depend>
  <exec_depend>chomp_lite</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
