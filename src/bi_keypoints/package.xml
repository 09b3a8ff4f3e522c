<?xml version="1.0"?>
<package format="2">
  <name>bi_keypoints</name>
  <version>0.1.0</version>
  <description>RGB-D perception for Bayesian Intention: MediaPipe face and hand landmarks, robust depth deprojection, head pose with solvePnP, and the keypoints node that publishes bi_msgs/PersonKeypoints and a head TF frame.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bi_conversions</exec_depend>  <!-- the parameter loader -->
  <exec_depend>bi_geometry</exec_depend>
  <exec_depend>bi_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <test_depend>rostest</test_depend>
</package>
