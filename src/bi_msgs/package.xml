<?xml version="1.0"?>
<package format="2">
  <name>bi_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of the Bayesian Intention human-robot collaboration stack:
    person keypoints, scene objects, the intent posterior, the virtual obstacle, the task state
    and the planner service.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>trajectory_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
