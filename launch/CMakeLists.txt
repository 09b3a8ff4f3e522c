cmake_minimum_required(VERSION 3.0.2)
project(bi_bringup)
find_package(catkin REQUIRED)
# the workspace's graph binds to loopback unless the user sets ROS_IP / ROS_HOSTNAME
catkin_add_env_hooks(50.bi_loopback SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)
catkin_package()
