cmake_minimum_required(VERSION 3.0.2)
project(bi_keypoints)
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()
catkin_install_python(PROGRAMS nodes/keypoints_node scripts/bench_keypoints.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
