<?xml version="1.0"?>
<package format="2">
  <name>bi_tabletop</name>
  <version>0.1.0</version>
  <description>The one home of the paper's tabletop layout numbers (objects, table, bowl, the person's head, shoulder and resting wrist) in the UR5's base_link frame: plain Python tuples, no ROS, no numpy. The dataset generator (bi_intent_ros), the planner (chomp_lite), the simulator and the demo all take them from here; the robot's home pose and pre-grasp height, and the layout as numpy collision boxes and pre-grasp tcp poses.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
