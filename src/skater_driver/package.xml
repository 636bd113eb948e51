<?xml version="1.0"?>
<package format="3">
  <name>skater_driver</name>
  <version>0.1.0</version>
  <description>The monitor: 2500 Hz sliding-mode joint loops over CAN to the interface box (ROS-free core library, roscpp node, monitor CLI).</description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>skater_description</depend>
  <depend>skater_can</depend>
  <depend>skater_params</depend>
  <depend>skater_msgs</depend>
  <depend>actionlib</depend>
  <depend>std_srvs</depend>
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>sensor_msgs</depend>
  <build_depend>rosgraph_msgs</build_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <depend>diagnostic_updater</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>diagnostic_msgs</depend>
  <test_depend>rostest</test_depend>
  <exec_depend>rospy</exec_depend>  <!-- scripts/soak_realtime -->
  <test_depend>rospy</test_depend>
  <depend>skater_sim</depend>
  <depend>yaml-cpp</depend>
  <depend>zlib</depend>
  <depend>libedit-dev</depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
