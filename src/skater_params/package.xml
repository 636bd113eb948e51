<?xml version="1.0"?>
<package format="3">
  <name>skater_params</name>
  <version>0.1.0</version>
  <description>
    The workspace's one parameter reader: a node's private parameters flattened into typed
    values (ROS-free), read with defaults, allowed ranges and messages that name the resolved key.
    The driver and the simulator read their configs through it.
  </description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <!-- ros_params.h (header only, for the nodes, which depend on roscpp themselves) flattens a
       ros::NodeHandle's parameters; the library does not link roscpp -->
  <build_export_depend>roscpp</build_export_depend>
  <test_depend>rosunit</test_depend>
</package>
