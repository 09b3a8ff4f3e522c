<launch>
  <!-- keypoints_node on a RealSense-style camera. Start the camera first, with depth aligned to
       colour, e.g. `roslaunch realsense2_camera rs_camera.launch align_depth:=true`. -->
  <arg name="camera" default="/camera" doc="Camera namespace (realsense2_camera's 'camera' arg)"/>
  <arg name="colour_topic" default="$(arg camera)/color/image_raw" doc="rgb8/bgr8 colour image"/>
  <arg name="depth_topic" default="$(arg camera)/aligned_depth_to_color/image_raw"
       doc="16UC1 (mm) or 32FC1 (m) depth, aligned to the colour image"/>
  <arg name="info_topic" default="$(arg camera)/color/camera_info" doc="the COLOUR stream's CameraInfo"/>
  <arg name="hand" default="right" doc="working hand: right, left or nearest (needs objects_topic)"/>
  <arg name="objects_topic" default="scene/objects" doc="bi_msgs/SceneObjects for hand:=nearest"/>
  <arg name="person_id" default="" doc="id in the message; the head frame becomes head_ID (bi_head if empty)"/>
  <arg name="publish_annotated" default="false" doc="publish ~annotated for rviz"/>
  <arg name="mirrored" default="false" doc="true only for mirrored (selfie) images"/>
  <node pkg="bi_keypoints" type="keypoints_node" name="keypoints_node" output="screen">
    <remap from="/camera/color/image_raw" to="$(arg colour_topic)"/>
    <remap from="/camera/aligned_depth_to_color/image_raw" to="$(arg depth_topic)"/>
    <remap from="/camera/color/camera_info" to="$(arg info_topic)"/>
    <remap from="scene/objects" to="$(arg objects_topic)"/>
    <param name="hand" value="$(arg hand)"/>
    <param name="person_id" value="$(arg person_id)"/>
    <param name="publish_annotated" value="$(arg publish_annotated)"/>
    <param name="mirrored" value="$(arg mirrored)"/>
  </node>
</launch>
