<launch>
  <!-- The camera computer's half of the graph: the camera's static transform (base_link ->
       camera from scene.yaml), the intent node and the keypoints source. Runs alone against a
       master elsewhere:
         export ROS_MASTER_URI=http://ROBOT_IP:11311 ROS_IP=THIS_HOST_IP
         roslaunch bi_bringup camera_host.launch source:=keypoints        (a live camera)
         roslaunch bi_bringup camera_host.launch source:=replay           (a recorded dataset)
       source:=none starts no keypoints source (the demo's episode node plays the person).
       Included by bi_intent_ros/demo.launch with source:=none. -->
  <arg name="source" default="replay" doc="keypoints (bi_keypoints' RealSense node), replay (replay_node on the dataset) or none"/>
  <arg name="dataset" default="$(find bi_intent_ros)/data/mrl1_default" doc="mrl-1 dataset: scene.yaml gives the camera transform and the objects"/>
  <arg name="model" default="$(find bi_intent_ros)/models/switching_intention.yaml" doc="intent model file (bi-intent train)"/>
  <arg name="split" default="test" doc="source:=replay: the split played"/>
  <arg name="loop" default="false" doc="source:=replay: start over when it ends"/>
  <arg name="camera" default="/camera" doc="source:=keypoints: the camera driver's namespace"/>
  <arg name="probe_out" default="" doc="JSON file for this host's posterior latency (hrc_demo link_probe); empty: none"/>
  <arg name="clock_offset" default="0.0" doc="s added to the heartbeat's stamps (a test of the robot side's clock checks)"/>

  <node pkg="bi_intent_ros" type="scene_tf_publisher" name="scene_tf_publisher">
    <param name="scene_yaml" value="$(arg dataset)/scene.yaml"/>
  </node>

  <node pkg="bi_intent_ros" type="intent_node" name="intent_node" output="screen" respawn="true" respawn_delay="1">
    <rosparam file="$(find bi_intent_ros)/config/intent.yaml" command="load"/>
    <param name="scene_yaml" value="$(arg dataset)/scene.yaml"/>
    <param name="model" value="$(arg model)"/>
  </node>

  <!-- the heartbeat the robot's executive watches (link lost: the arm holds) and this host's
       posterior latency -->
  <node pkg="hrc_demo" type="link_probe" name="camera_link_probe">
    <param name="host" value="camera"/>
    <param name="heartbeat_rate" value="20"/>
    <param name="out" value="$(arg probe_out)"/>
    <param name="clock_offset" value="$(arg clock_offset)"/>
  </node>

  <node if="$(eval arg('source') == 'replay')" pkg="bi_intent_ros" type="replay_node" name="replay_node" output="screen">
    <param name="dataset" value="$(arg dataset)"/>
    <param name="split" value="$(arg split)"/>
    <param name="loop" value="$(arg loop)"/>
  </node>

  <include if="$(eval arg('source') == 'keypoints')" file="$(find bi_keypoints)/launch/keypoints.launch">
    <arg name="camera" value="$(arg camera)"/>
  </include>
</launch>
