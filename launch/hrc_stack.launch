<launch>
  <!-- The robot side of the demo, reusable without the person replay: the UR5 description and
       its TF (robot_state_publisher), the pybullet simulator, the virtual obstacle and task
       nodes, the planner and the robot executive. Included by bi_intent_ros/demo.launch. -->
  <arg name="planner_node" default="true" doc="start chomp_lite's planner_node (else the executive plans in-process with the same library)"/>
  <arg name="planner_service" default="/plan_trajectory" doc="PlanTrajectory service the executive calls"/>
  <arg name="sim_rate" default="240" doc="simulator steps per second"/>
  <arg name="sim" default="true" doc="start the pybullet simulator (false: a real driver in its place)"/>
  <arg name="link_timeout" default="0" doc="s without /camera_host/heartbeat before the executive holds the arm (0: not watched)"/>
  <arg name="command_topic" default="/arm_controller/command" doc="joint_trajectory_controller command topic of the arm (the executive's, or the monitor's with ssm)"/>
  <arg name="ssm" default="true" doc="run bi_safety's speed and separation monitor between the executive and the arm (research software, not a certified safety function)"/>
  <!-- with the monitor the executive follows the simulator's status (trajectory done on the
       monitor-scaled clock): the trajectory_controller port times its progress on the planned
       clock, so a slowed trajectory would look finished early (see src/bi_safety/README.md) -->
  <arg name="robot_interface" default="$(eval 'sim' if arg('ssm') else 'trajectory_controller')" doc="the executive's arm interface: trajectory_controller (joint_trajectory_controller's command topic, what ur_robot_driver takes) or sim (the simulator's sim/command and sim/status)"/>

  <param name="robot_description" textfile="$(find ur5_description)/urdf/ur5.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="100"/>
  </node>

  <node if="$(arg sim)" pkg="hrc_sim" type="sim_node" name="sim" output="screen">
    <param name="rate" value="$(arg sim_rate)"/>
    <!-- with the monitor, its silence for 0.5 s holds the arm -->
    <param if="$(arg ssm)" name="speed_scale_timeout" value="0.5"/>
    <remap from="keypoints" to="/person/keypoints"/>
    <remap from="arm_controller/command" to="$(arg command_topic)"/>
  </node>

  <!-- with ssm the executive's commands reach the arm through the monitor
       (safety/arm_command -> the arm's command topic) -->
  <node if="$(arg ssm)" pkg="bi_safety" type="ssm_monitor" name="ssm_monitor" output="screen">
    <remap from="keypoints" to="/person/keypoints"/>
    <remap from="arm_controller/command" to="$(arg command_topic)"/>
  </node>

  <include file="$(find ur5_virtual_obstacle)/launch/virtual_obstacle.launch"/>

  <!-- the executive checks its motion against every new obstacle and asks for a new plan
       itself, so the planner's own replanning mode stays off (one replanner) -->
  <node if="$(arg planner_node)" pkg="chomp_lite" type="planner_node" name="planner_node" output="screen">
    <param name="replanning" value="false"/>
  </node>

  <!-- respawned when it dies: the new executive picks up the current subtask from task_node's
       latched state and the simulator's gripper (see src/hrc_demo/README.md, robustness) -->
  <node pkg="hrc_demo" type="executive" name="executive" output="screen" respawn="true" respawn_delay="1">
    <param name="planner_service" value="$(arg planner_service)"/>
    <param name="link_timeout" value="$(arg link_timeout)"/>
    <param name="robot_interface" value="$(arg robot_interface)"/>
    <remap unless="$(arg ssm)" from="arm_controller/command" to="$(arg command_topic)"/>
    <remap if="$(arg ssm)" from="arm_controller/command" to="safety/arm_command"/>
    <remap if="$(arg ssm)" from="sim/command" to="safety/arm_command"/>
  </node>
</launch>
