<launch>
  <!-- A dataset replay through the intent node (bi_intent_ros/intent.launch) with the virtual
       obstacle and the task sequence, and rviz showing the obstacle's markers.
       roslaunch ur5_virtual_obstacle replay.launch [dataset:=DIR] [split:=test] [rviz:=false] -->
  <arg name="dataset" default="$(find bi_intent_ros)/data/mrl1_default" doc="mrl-1 dataset folder"/>
  <arg name="split" default="test" doc="split to replay: train, test or all"/>
  <arg name="rate" default="1.0" doc="replay speed as a multiple of the dataset's fps"/>
  <arg name="loop" default="false" doc="start the replay over when it ends"/>
  <arg name="rviz" default="true" doc="start rviz with the workspace's rviz/demo.rviz"/>
  <include file="$(find bi_intent_ros)/launch/intent.launch">
    <arg name="dataset" value="$(arg dataset)"/>
    <arg name="split" value="$(arg split)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="rviz" value="false"/>
  </include>
  <include file="$(find ur5_virtual_obstacle)/launch/virtual_obstacle.launch"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz_obstacle"
        args="-d $(find bi_intent_ros)/../../rviz/demo.rviz"/>
</launch>
