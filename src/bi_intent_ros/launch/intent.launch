<launch>
  <!-- Bayesian Intention on a ROS graph: the scene's static camera->base transform, a dataset
       replay (or live keypoints on /person/keypoints), the intent node and rviz.
       roslaunch bi_intent_ros intent.launch [dataset:=DIR] [split:=test] [rate:=1] [rviz:=false]
       roslaunch bi_intent_ros intent.launch record:=true bag:=$PWD/out/s.bag   (then bi-intent score-bag
       or export-bag) -->
  <arg name="dataset" default="$(find bi_intent_ros)/data/mrl1_default" doc="mrl-1 dataset folder (its scene.yaml gives the transform and objects)"/>
  <arg name="split" default="test" doc="split to replay: train, test or all"/>
  <arg name="trajectory" default="" doc="replay only this trajectory id (overrides split)"/>
  <arg name="model" default="" doc="model file from bi-intent train; empty = the shipped default model"/>
  <arg name="rate" default="1.0" doc="replay speed as a multiple of the dataset's fps"/>
  <arg name="loop" default="false" doc="start the replay over when it ends"/>
  <arg name="replay" default="true" doc="false: no replay, keypoints come from a live publisher"/>
  <arg name="sim_time" default="$(arg replay)" doc="/use_sim_time with the replay's /clock (stamps keep the dataset's spacing at any rate)"/>
  <arg name="rviz" default="true" doc="start rviz with rviz/intent.rviz"/>
  <arg name="headless" default="false" doc="true: no GUI at all (overrides rviz)"/>
  <arg name="record" default="false" doc="rosbag record the posterior, ground truth, keypoints, scene objects and /tf_static"/>
  <arg name="bag" default="$(find bi_bringup)/../out/bi_intent_session.bag" doc="bag file written when record is true (its folder is created; an existing bag is refused unless force)"/>
  <arg name="force" default="false" doc="true: record over an existing bag"/>
  <arg name="config" default="$(find bi_intent_ros)/config/intent.yaml" doc="intent_node parameters"/>

  <param name="/use_sim_time" value="$(arg sim_time)"/>

  <node pkg="bi_intent_ros" type="scene_tf_publisher" name="scene_tf_publisher" required="true">
    <param name="scene_yaml" value="$(arg dataset)/scene.yaml"/>
    <!-- under sim time the age gate counts replay seconds: keep it at ~1 s of wall time -->
    <param if="$(arg sim_time)" name="max_age" value="$(eval 1.0 * float(arg('rate')))"/>
    <param if="$(arg sim_time)" name="max_future" value="$(eval 0.5 * float(arg('rate')))"/>
  </node>

  <node pkg="bi_intent_ros" type="intent_node" name="intent_node" output="screen" required="true">
    <rosparam file="$(arg config)" command="load"/>
    <param name="model" value="$(arg model)"/>
    <param name="scene_yaml" value="$(arg dataset)/scene.yaml"/>
    <!-- under sim time the age gate counts replay seconds: keep it at ~1 s of wall time -->
    <param if="$(arg sim_time)" name="max_age" value="$(eval 1.0 * float(arg('rate')))"/>
    <param if="$(arg sim_time)" name="max_future" value="$(eval 0.5 * float(arg('rate')))"/>
  </node>

  <node if="$(arg replay)" pkg="bi_intent_ros" type="replay_node" name="replay_node" output="screen">
    <param name="dataset" value="$(arg dataset)"/>
    <param name="split" value="$(arg split)"/>
    <param name="trajectory" value="$(arg trajectory)"/>
    <param name="rate_scale" value="$(arg rate)"/>
    <param name="loop" value="$(arg loop)"/>
    <rosparam if="$(arg record)">wait_for_subscribers: {keypoints: 2, ground_truth: 1}</rosparam>
    <!-- give the recorder time to connect to the intent node's posterior too -->
    <param if="$(arg record)" name="start_delay" value="1.0"/>
  </node>

  <node if="$(arg record)" pkg="bi_intent_ros" type="session_recorder" name="intent_recorder" output="screen"
        args="--force $(arg force) $(arg bag) /intent/posterior /intent/ground_truth /person/keypoints /replay/trajectory /scene/objects /tf_static"/>

  <node if="$(eval arg('rviz') and not arg('headless'))" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find bi_intent_ros)/../../rviz/intent.rviz"/>
</launch>
