<?xml version="1.0"?>
<package format="3">
  <name>skater_sim</name>
  <version>0.1.0</version>
  <description>
    The rig and its interface box simulated on the same CAN protocol: ROS-free Lagrangian physics of
    the three-body skater (variational integrator, stick-slip friction, tether, tilt, hard stops,
    DC motors, sensors), the interface-box emulation, and the thin roscpp node.
  </description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>skater_description</depend>
  <depend>skater_can</depend>
  <depend>skater_params</depend>
  <depend>skater_msgs</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>tf2_ros</depend>
  <depend>geometry_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
