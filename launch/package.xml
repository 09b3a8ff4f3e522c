<?xml version="1.0"?>
<package format="2">
  <name>bi_bringup</name>
  <version>0.1.0</version>
  <description>The workspace's launch files (the top-level launch/ folder): the robot-side
    human-robot collaboration stack that demo.launch and a real-robot setup both include.
    Being a package lets `$(find bi_bringup)` locate it and roslaunch-check validate it.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>ur5_description</exec_depend>
  <exec_depend>ur5_virtual_obstacle</exec_depend>
  <exec_depend>chomp_lite</exec_depend>
  <exec_depend>hrc_sim</exec_depend>
  <exec_depend>bi_safety</exec_depend>
  <exec_depend>hrc_demo</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>bi_intent_ros</exec_depend>
  <exec_depend>bi_keypoints</exec_depend>
</package>
