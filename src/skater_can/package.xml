<?xml version="1.0"?>
<package format="3">
  <name>skater_can</name>
  <version>0.1.0</version>
  <description>
    CAN protocol of the skater interface box (DBC spec, ROS-free C++17 codec) and bus layer:
    SocketCAN, cannelloni-compatible UDP, in-process loopback and a scripted test bus,
    candump log reader/writer.
  </description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>can-utils</test_depend>
</package>
