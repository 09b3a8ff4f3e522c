<?xml version="1.0"?>
<package format="2">
  <name>bi_intent_ros</name>
  <version>0.1.0</version>
  <description>Bayesian Intention: features, Bayesian network, CPT learning, datasets and metrics (plain Python), with the intent, replay and keypoints nodes and the demo launch file.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bi_cli</exec_depend>  <!-- the refusal to overwrite an output of its commands -->
  <exec_depend>bi_geometry</exec_depend>
  <exec_depend>bi_tabletop</exec_depend>  <!-- the generator's scene: objects and the person's points -->
  <exec_depend>bi_msgs</exec_depend>
  <exec_depend>bi_conversions</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>  <!-- intent_node: per-source drops on /diagnostics -->
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- demo.launch composes the whole system (launch/ = bi_bringup, the demo nodes) -->
  <exec_depend>bi_bringup</exec_depend>
  <exec_depend>hrc_demo</exec_depend>
</package>
