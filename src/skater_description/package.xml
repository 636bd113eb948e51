<?xml version="1.0"?>
<package format="3">
  <name>skater_description</name>
  <version>0.1.0</version>
  <description>
    URDF of the Berkeley LYMPH planar skater rig (Walsh and Sastry, UCB/ERL M91/35), rviz
    configuration, display and replay launch files, and the ROS-free inertia model library
    (reduced k_ij of the memo's Prop. 2, pinned and free-floating).
  </description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>liburdfdom-dev</build_depend>
  <depend>eigen</depend>
  <depend>urdfdom</depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-lxml</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>joint_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>liburdfdom-tools</test_depend>
</package>
