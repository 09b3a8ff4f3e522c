<?xml version="1.0"?>
<package format="2">
  <name>bi_conversions</name>
  <version>0.1.0</version>
  <description>The one home of the conversions between the stack's messages (bi_msgs, geometry_msgs, trajectory_msgs) and the libraries' plain types, with their validation: keypoints to points, a transform to a 4 x 4, a JointTrajectory to and from a bi_robot JointPath, a VirtualObstacle's spheres to and from (centre, radius) pairs. Needs the message classes, not a ROS master.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bi_msgs</exec_depend>
  <exec_depend>bi_geometry</exec_depend>
  <exec_depend>bi_robot</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>genpy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
