<?xml version="1.0"?>
<package format="2">
  <name>bi_cli</name>
  <version>0.1.0</version>
  <description>The command-line conventions every tool of the workspace shares (bi-intent, chomp-bench, hrc-bench, the benchmark scripts): an output that already exists is refused unless --force, with one line naming the file. Plain Python, no ROS.</description>
  <maintainer email="maintainers@bi-intent.org">BI maintainers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>python3-pytest</test_depend>
</package>
