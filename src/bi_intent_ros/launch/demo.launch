<launch>
  <!-- The demo (paper V-B): a pybullet UR5 and a replayed person make a bowl of cereal together.
       roslaunch bi_intent_ros demo.launch [headless:=true] [scenario:=paper|banana|milk] [seed:=0] [rviz:=true] [ssm:=false]
       Ends by itself when the episode ends; outputs in out/demo/ (report.json, report.md, images). -->
  <arg name="headless" default="false" doc="true: no display needed (rviz under Xvfb, screenshots into out/demo)"/>
  <arg name="scenario" default="paper" doc="paper (both cases in turn), banana or milk (one case), leave (the person walks away mid-reach)"/>
  <arg name="seed" default="0" doc="0: the default trajectories; > 0: drawn from the test split"/>
  <arg name="repeats" default="1" doc="run the scenario's cases this many times in turn (reaction time samples)"/>
  <arg name="rviz" default="true" doc="start rviz (under Xvfb when headless)"/>
  <arg name="viz_nice" default="10" doc="niceness of rviz (and its X server when headless): the pictures yield the CPU to the nodes between the camera and the arm; 0 runs them as the others"/>
  <arg name="dataset" default="$(find bi_intent_ros)/data/mrl1_default" doc="mrl-1 dataset of the person"/>
  <arg name="out_dir" default="$(dirname)/../../../out/demo" doc="where the report and images go"/>
  <arg name="model" default="$(find bi_intent_ros)/models/switching_intention.yaml"
       doc="intent model file (bi-intent train); the paper's network is models/default.yaml"/>
  <arg name="planner_node" default="true" doc="use chomp_lite's planner_node service (false: the executive plans in-process)"/>
  <arg name="ssm" default="true" doc="run the speed and separation monitor (bi_safety) between the executive and the arm; false: leave it out"/>
  <arg name="case_timeout" default="60" doc="s, a case that takes longer is ended and noted in the report"/>

  <!-- the two hosts' halves on this one host (scripts/run-demo-two-hosts.sh runs them in two
       network namespaces); the episode node plays the person on the camera side -->
  <include file="$(find bi_bringup)/camera_host.launch">
    <arg name="source" value="none"/>
    <arg name="dataset" value="$(arg dataset)"/>
    <arg name="model" value="$(arg model)"/>
  </include>

  <include file="$(find bi_bringup)/robot_host.launch">
    <arg name="planner_node" value="$(arg planner_node)"/>
    <arg name="ssm" value="$(arg ssm)"/>
  </include>

  <node pkg="hrc_demo" type="episode_node" name="episode" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="repeats" value="$(arg repeats)"/>
    <param name="dataset" value="$(arg dataset)"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="case_timeout" value="$(arg case_timeout)"/>
  </node>

  <node if="$(eval arg('rviz') and not arg('headless'))" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find bi_bringup)/../rviz/demo.rviz" launch-prefix="nice -n $(arg viz_nice)"/>
  <node if="$(eval arg('rviz') and arg('headless'))" pkg="hrc_demo" type="headless_rviz" name="headless_rviz"
        launch-prefix="nice -n $(arg viz_nice)">
    <param name="config" value="$(find bi_bringup)/../rviz/demo.rviz"/>
  </node>
</launch>
