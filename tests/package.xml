<?xml version="1.0"?>
<package format="3">
  <name>skater_tests</name>
  <version>0.1.0</version>
  <description>System-level rostest suites of the skater workspace.</description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>rospkg</test_depend>
  <test_depend>rviz</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>std_srvs</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>skater_description</test_depend>
  <test_depend>skater_msgs</test_depend>
  <test_depend>skater_bringup</test_depend>
  <test_depend>skater_planner</test_depend>
  <test_depend>skater_sim</test_depend>
  <test_depend>skater_driver</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-matplotlib</test_depend>
</package>
