<?xml version="1.0"?>
<package format="2">
  <name>bi_person</name>
  <version>0.1.0</version>
  <description>The person side's plain-Python library, shared by the simulator (hrc_sim) and the safety monitor (bi_safety): the person's body (head, upper arm, forearm, hand capsules) from the face and hand keypoints. numpy only: no ROS, no pybullet.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
