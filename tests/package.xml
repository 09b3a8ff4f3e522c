<?xml version="1.0"?>
<package format="2">
  <name>bi_workspace_tests</name>
  <version>0.1.0</version>
  <description>Workspace-level tests: rostest suites across packages and pytest suites.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bi_intent_ros</exec_depend>
  <exec_depend>rostest</exec_depend>
</package>
