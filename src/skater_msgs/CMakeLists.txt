cmake_minimum_required(VERSION 3.10)
project(skater_msgs)

find_package(catkin REQUIRED COMPONENTS actionlib_msgs message_generation std_msgs trajectory_msgs)

add_message_files(FILES ControllerState.msg InertiaCoefficients.msg JointScript.msg ScriptProgress.msg
  SimGroundTruth.msg)
add_service_files(FILES DriverAdvance.srv DriverCalibrate.srv DriverGetState.srv DriverLoadScript.srv
  DriverMove.srv DriverRunScript.srv DriverSaveData.srv PlanReorient.srv SimInjectFault.srv SimReset.srv
  SimSetPhysics.srv)
add_action_files(FILES FollowScript.action Reorient.action)
generate_messages(DEPENDENCIES actionlib_msgs std_msgs trajectory_msgs)

catkin_package(CATKIN_DEPENDS actionlib_msgs message_runtime std_msgs trajectory_msgs)

# No tests here: a round trip through the generated serializers tests ROS, not the project. The
# conventions the project relies on (mode constants against the driver's enum, box states,
# plan methods) are checked in tests/test/test_msg_conventions.py.
