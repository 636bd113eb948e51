<?xml version="1.0"?>
<package format="3">
  <name>skater_sim</name>
  <version>0.1.0</version>
  <description>The rig and its interface box simulated on the same CAN protocol (roscpp).</description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
