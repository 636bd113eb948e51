<?xml version="1.0"?>
<package format="3">
  <name>skater_planner</name>
  <version>0.1.0</version>
  <description>The scripter: geometric-phase reorientation planning, joint scripts out (rospy).</description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
