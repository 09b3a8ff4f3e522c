cmake_minimum_required(VERSION 3.0.2)
project(bi_bringup)
find_package(catkin REQUIRED)
catkin_package()
