<launch>
  <!-- The virtual obstacle and the task sequence, over the topics of the intent pipeline. -->
  <arg name="config" default="$(find ur5_virtual_obstacle)/config/virtual_obstacle.yaml"
       doc="YAML with obstacle_node and task_node parameters"/>
  <arg name="obstacle" default="true" doc="start obstacle_node"/>
  <arg name="tasks" default="true" doc="start task_node"/>
  <rosparam command="load" file="$(arg config)"/>
  <node if="$(arg obstacle)" pkg="ur5_virtual_obstacle" type="obstacle_node" name="obstacle_node" output="screen"/>
  <node if="$(arg tasks)" pkg="ur5_virtual_obstacle" type="task_node" name="task_node" output="screen"/>
</launch>
