<?xml version="1.0"?>
<package format="3">
  <name>skater_driver</name>
  <version>0.1.0</version>
  <description>The monitor: 2500 Hz sliding-mode joint loops over SocketCAN to the interface box (roscpp).</description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
