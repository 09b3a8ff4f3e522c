<?xml version="1.0"?>
<package format="2">
  <name>bi_geometry</name>
  <version>0.1.0</version>
  <description>The workspace's one home of rotation conversions: rotation matrix and quaternion in ROS order (x, y, z, w), explicit converters to the (w, x, y, z) order of python-fcl and pytransform3d, rigid 4x4 transforms and tf-style point transforms. Plain numpy, no ROS.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- the tests check the (w, x, y, z) converters against python-fcl itself (pip, requirements.txt) -->
  <test_depend>python3-pytest</test_depend>
</package>
