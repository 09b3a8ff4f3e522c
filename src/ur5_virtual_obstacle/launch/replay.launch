<launch>
  <!-- A dataset replay through the intent node (bi_intent_ros/intent.launch) with the virtual
       obstacle and the task sequence, and rviz showing the obstacle's markers.
       roslaunch ur5_virtual_obstacle replay.launch [dataset:=DIR] [split:=test] [rviz:=false] [headless:=true]
       rviz view: the workspace's rviz/replay.rviz (markers only: the replay has no robot). -->
  <arg name="dataset" default="$(find bi_intent_ros)/data/mrl1_default" doc="mrl-1 dataset folder"/>
  <arg name="split" default="test" doc="split to replay: train, test or all"/>
  <arg name="rate" default="1.0" doc="replay speed as a multiple of the dataset's fps"/>
  <arg name="loop" default="false" doc="start the replay over when it ends"/>
  <arg name="rviz" default="true" doc="start rviz with the workspace's rviz/replay.rviz"/>
  <arg name="headless" default="false" doc="true: rviz under Xvfb (hrc_demo headless_rviz, /headless_display for screenshots)"/>
  <arg name="trajectory" default="" doc="replay only this trajectory id (e.g. milk_08)"/>
  <include file="$(find bi_intent_ros)/launch/intent.launch">
    <arg name="dataset" value="$(arg dataset)"/>
    <arg name="split" value="$(arg split)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="trajectory" value="$(arg trajectory)"/>
    <arg name="rviz" value="false"/>
  </include>
  <include file="$(find ur5_virtual_obstacle)/launch/virtual_obstacle.launch"/>
  <node if="$(eval arg('rviz') and not arg('headless'))" pkg="rviz" type="rviz" name="rviz_obstacle"
        args="-d $(find bi_intent_ros)/../../rviz/replay.rviz"/>
  <node if="$(eval arg('rviz') and arg('headless'))" pkg="hrc_demo" type="headless_rviz" name="headless_rviz">
    <param name="config" value="$(find bi_intent_ros)/../../rviz/replay.rviz"/>
  </node>
</launch>
