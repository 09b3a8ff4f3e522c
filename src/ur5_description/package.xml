<?xml version="1.0"?>
<package format="2">
  <name>ur5_description</name>
  <version>0.1.0</version>
  <description>URDF of the UR5 with a simple parallel gripper, written from the UR5's published kinematic parameters with primitive collision geometry; the one source of the arm's kinematics.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
