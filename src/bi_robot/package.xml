<?xml version="1.0"?>
<package format="2">
  <name>bi_robot</name>
  <version>0.1.0</version>
  <description>The robot side's plain-Python library, shared by the executive (hrc_demo) and the simulator (hrc_sim): the timed joint path and its follower (joint_trajectory_controller semantics), the UR5's joint names, the top-down IK on the planner's kinematic model. numpy (and chomp_lite's kinematics): no ROS, no pybullet.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>bi_geometry</exec_depend>  <!-- ik.py: quaternions -->
  <exec_depend>chomp_lite</exec_depend>  <!-- ik.py: the kinematic model (chomp_lite.kinematics) -->
  <test_depend>bi_tabletop</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
