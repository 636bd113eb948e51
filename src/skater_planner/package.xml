<?xml version="1.0"?>
<package format="3">
  <name>skater_planner</name>
  <version>0.1.0</version>
  <description>The scripter: geometric-phase reorientation planning of the planar skater (Walsh &amp; Sastry
    1991, ch. 3), a ROS-free Python library, the scripter CLI and the planner node (rospy).</description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>
  <depend>skater_description</depend>
  <depend>skater_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rospkg</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- 3-D planner (skater_planner.spatial): rviz playback of Example Satellite 1 -->
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
</package>
