<launch>
  <!-- The robot computer's half of the graph: the master (roslaunch starts one when
       ROS_MASTER_URI names this host and none runs), the robot description, the obstacle and
       task nodes, the planner, the executive, the speed and separation monitor (ssm:=true;
       demo.launch sets it, the two-host demo does not) and the simulator (or, sim:=false, nothing in its
       place: start the UR driver yourself, see README "real camera and robot").
         export ROS_MASTER_URI=http://THIS_HOST_IP:11311 ROS_IP=THIS_HOST_IP
         roslaunch bi_bringup robot_host.launch [sim:=false command_topic:=/scaled_pos_joint_traj_controller/command]
       The camera host (camera_host.launch) joins this master. Included by demo.launch. -->
  <arg name="sim" default="true" doc="start the pybullet simulator (false: a real driver provides the controller and /joint_states)"/>
  <arg name="planner_node" default="true" doc="start chomp_lite's planner_node (else the executive plans in-process)"/>
  <arg name="command_topic" default="/arm_controller/command" doc="the joint_trajectory_controller's command topic the executive publishes on (UR driver: /scaled_pos_joint_traj_controller/command)"/>
  <arg name="link_timeout" default="0.5" doc="s without the camera host's heartbeat before the arm holds (0: not watched)"/>
  <arg name="ssm" default="false" doc="bi_safety's speed and separation monitor between the executive and the arm (research software, not a certified safety function; demo.launch turns it on; with it the executive reads the simulator's sim/status, so not with sim:=false yet)"/>

  <include file="$(find bi_bringup)/hrc_stack.launch">
    <arg name="planner_node" value="$(arg planner_node)"/>
    <arg name="sim" value="$(arg sim)"/>
    <arg name="command_topic" value="$(arg command_topic)"/>
    <arg name="link_timeout" value="$(arg link_timeout)"/>
    <arg name="ssm" value="$(arg ssm)"/>
  </include>
</launch>
