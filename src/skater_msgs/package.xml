<?xml version="1.0"?>
<package format="3">
  <name>skater_msgs</name>
  <version>0.1.0</version>
  <description>Messages, services and actions of the skater stack.</description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
