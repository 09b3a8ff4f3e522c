cmake_minimum_required(VERSION 3.0.2)
project(bi_msgs)
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs trajectory_msgs)
add_message_files(FILES
  Keypoint.msg PersonKeypoints.msg SceneObject.msg SceneObjects.msg IntentHypothesis.msg
  ModalityEvidence.msg IntentPosterior.msg Sphere.msg VirtualObstacle.msg CollisionBox.msg
  TaskState.msg SimStatus.msg SafetyStatus.msg)
add_service_files(FILES PlanTrajectory.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs trajectory_msgs)
catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs trajectory_msgs)
