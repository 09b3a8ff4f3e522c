# Top level of the catkin workspace. The repository root is the source space: catkin finds the
# packages under src/ and the test package under tests/ (hidden folders, build/ and devel/ are
# skipped). This file only hands over to catkin's own top-level logic.
cmake_minimum_required(VERSION 3.0.2)
project(bi_intent_workspace NONE)
if(EXISTS /usr/share/catkin/cmake/toplevel.cmake)
  include(/usr/share/catkin/cmake/toplevel.cmake)
else()
  message(FATAL_ERROR "catkin not found: run 'make setup' (installs Debian's catkin)")
endif()
