cmake_minimum_required(VERSION 3.10)
project(skater_msgs)

find_package(catkin REQUIRED COMPONENTS actionlib_msgs message_generation std_msgs trajectory_msgs)

add_message_files(FILES ControllerState.msg InertiaCoefficients.msg JointScript.msg ScriptProgress.msg
  SimGroundTruth.msg)
add_service_files(FILES DriverAdvance.srv DriverCalibrate.srv DriverCommand.srv DriverGetState.srv DriverLoadScript.srv
  DriverMove.srv DriverRunScript.srv DriverSaveData.srv PlanReorient.srv SimInjectFault.srv SimReset.srv
  SimSetPhysics.srv)
add_action_files(FILES Reorient.action)
generate_messages(DEPENDENCIES actionlib_msgs std_msgs trajectory_msgs)

catkin_package(CATKIN_DEPENDS actionlib_msgs message_runtime std_msgs trajectory_msgs)

if(CATKIN_ENABLE_TESTING)
  # C++ message generation, checked by a round trip through the serializers. (The conventions
  # the project relies on are checked in skater_tests/test/test_msg_conventions.py.)
  catkin_add_gtest(test_msgs_cpp test/test_msgs.cpp)
  if(TARGET test_msgs_cpp)
    add_dependencies(test_msgs_cpp ${PROJECT_NAME}_generate_messages_cpp)
    target_include_directories(test_msgs_cpp PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(test_msgs_cpp ${catkin_LIBRARIES})
  endif()
endif()
