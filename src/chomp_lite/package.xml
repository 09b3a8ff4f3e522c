<?xml version="1.0"?>
<package format="2">
  <name>chomp_lite</name>
  <version>0.1.0</version>
  <description>UR5 kinematics from URDF, an FCL collision world and a CHOMP trajectory optimiser, with the planner node.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bi_cli</exec_depend>  <!-- the refusal to overwrite an output of its commands -->
  <exec_depend>bi_msgs</exec_depend>
  <exec_depend>bi_geometry</exec_depend>
  <exec_depend>bi_tabletop</exec_depend>  <!-- the tabletop layout, its collision boxes, the home pose -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>ur5_description</exec_depend>
  <exec_depend>ur5_virtual_obstacle</exec_depend>  <!-- ellipsoid spheres of the bench scenarios -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rostest</test_depend>
</package>
