<?xml version="1.0"?>
<package format="3">
  <name>skater_bringup</name>
  <version>0.1.0</version>
  <description>The skater experiment end to end: launch files of the simulated and the real rig and of
    replay, the reorientation experiment runner (open loop + closed-loop correction), bag plots
    (memo Figs. 4.4-4.6), a live terminal view, rviz ghost/trail helpers.</description>
  <maintainer email="skater@example.org">skater team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>skater_msgs</exec_depend>
  <exec_depend>skater_description</exec_depend>
  <exec_depend>skater_sim</exec_depend>
  <exec_depend>skater_driver</exec_depend>
  <exec_depend>skater_planner</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>diagnostic_aggregator</exec_depend>
  <exec_depend>rosdiagnostic</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>roslaunch</test_depend>
</package>
