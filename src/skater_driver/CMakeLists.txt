cmake_minimum_required(VERSION 3.10)
project(skater_driver)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS actionlib diagnostic_msgs diagnostic_updater nodelet pluginlib rosbag roscpp rosgraph_msgs sensor_msgs skater_can
  skater_description skater_msgs skater_params std_srvs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)  # /proc/config.gz: the kernel preemption model (start-up scheduling check)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS actionlib diagnostic_msgs diagnostic_updater nodelet pluginlib rosbag roscpp sensor_msgs skater_can skater_description
    skater_msgs skater_params std_srvs
  DEPENDS EIGEN3 YAML_CPP)

include_directories(include SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# ROS-free core: control law, estimator, scripts, validator, calibration, faults, timing, the
# per-cycle controller and the real-time loop. It links only the
# ROS-free skater_description_model and skater_can (no roscpp).
add_library(${PROJECT_NAME}_core
  src/calibration.cpp
  src/calibration_motion.cpp
  src/calibration_procedure.cpp
  src/config.cpp
  src/controller.cpp
  src/estimator.cpp
  src/faults.cpp
  src/feed_forward.cpp
  src/loop_client.cpp
  src/motor_output.cpp
  src/move.cpp
  src/progress.cpp
  src/quiet_hold.cpp
  src/recorder.cpp
  src/reset_handshake.cpp
  src/rt_loop.cpp
  src/script.cpp
  src/script_follower.cpp
  src/script_store.cpp
  src/script_validator.cpp
  src/sensor_checks.cpp
  src/sliding_mode.cpp
)
target_link_libraries(${PROJECT_NAME}_core ${skater_description_LIBRARIES} ${skater_can_LIBRARIES} ${skater_params_LIBRARIES} yaml-cpp
  Threads::Threads ZLIB::ZLIB)
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)
add_dependencies(${PROJECT_NAME}_core ${catkin_EXPORTED_TARGETS})

# The roscpp shell (src/node/driver_node.h), once, for the node (rosrun skater_driver driver) and
# the nodelet skater_driver/Driver (nodelet_plugins.xml: the in-process lockstep rig)
add_library(${PROJECT_NAME}_node src/node/driver_diagnostics.cpp src/node/driver_node.cpp src/node/follow_script_server.cpp
  src/node/ros_adapters.cpp)
target_link_libraries(${PROJECT_NAME}_node ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_node ${catkin_EXPORTED_TARGETS})
add_executable(driver src/node/driver_main.cpp)
target_link_libraries(driver ${PROJECT_NAME}_node)
add_library(${PROJECT_NAME}_nodelet src/node/driver_nodelet.cpp)
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_node ${catkin_LIBRARIES})

# The monitor command-line program: rosrun skater_driver monitor [COMMAND ...]. Its parsing and
# formatting are a ROS-free static library (gtest test_monitor_commands); line editing and
# history from libedit (BSD licensed, Debian libedit-dev; its readline-compatible API).
find_library(LIBEDIT_LIBRARY NAMES edit)
find_path(LIBEDIT_INCLUDE_DIR editline/readline.h)
if(NOT LIBEDIT_LIBRARY OR NOT LIBEDIT_INCLUDE_DIR)
  message(FATAL_ERROR "libedit not found (Debian: apt-get install libedit-dev; scripts/deps.sh installs it)")
endif()
add_library(${PROJECT_NAME}_monitor_commands STATIC src/monitor/commands.cpp)
target_compile_options(${PROJECT_NAME}_monitor_commands PRIVATE -Wall -Wextra)
add_executable(monitor src/monitor/monitor.cpp)
target_include_directories(monitor SYSTEM PRIVATE ${LIBEDIT_INCLUDE_DIR})
target_link_libraries(monitor ${PROJECT_NAME}_monitor_commands ${catkin_LIBRARIES} yaml-cpp ${LIBEDIT_LIBRARY})
add_dependencies(monitor ${catkin_EXPORTED_TARGETS})

# Real-time benchmark (prints figures; scripts/benchmark_jitter runs it).
get_filename_component(SKATER_URDF_PATH "${CMAKE_CURRENT_SOURCE_DIR}/../skater_description/urdf/skater.urdf" ABSOLUTE)
# against the simulator's box (skater_sim::Box + BoxRunner, ROS-free libraries)
find_package(skater_sim REQUIRED)
add_executable(jitter_bench bench/jitter_bench.cpp)
target_include_directories(jitter_bench SYSTEM PRIVATE ${skater_sim_INCLUDE_DIRS})
target_link_libraries(jitter_bench ${PROJECT_NAME}_core ${skater_sim_LIBRARIES})
target_compile_definitions(jitter_bench PRIVATE SKATER_URDF="${SKATER_URDF_PATH}")

install(TARGETS driver jitter_bench monitor
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_node ${PROJECT_NAME}_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config doc launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/benchmark_jitter
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# the real-time soak (sim + driver on their own master; prints figures, not a test)
catkin_install_python(PROGRAMS scripts/soak_realtime
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # controller and rt_loop close the loop around the simulator's box (test/rig_fixture.h)
  foreach(t sliding_mode velocity_estimator script script_validator calibration faults sensor_checks spsc_timing
      controller config rt_loop move estimator quiet_hold reset_handshake feed_forward script_store progress
      loop_client)
    catkin_add_gtest(test_${t} test/test_${t}.cpp test/test_main.cpp)
    if(TARGET test_${t})
      target_include_directories(test_${t} SYSTEM PRIVATE ${skater_sim_INCLUDE_DIRS})
      target_link_libraries(test_${t} ${PROJECT_NAME}_core ${skater_sim_LIBRARIES})
      target_compile_definitions(test_${t} PRIVATE SKATER_URDF="${SKATER_URDF_PATH}"
        SKATER_DRIVER_YAML="${CMAKE_CURRENT_SOURCE_DIR}/config/driver.yaml")
    endif()
  endforeach()
  # the monitor CLI's parsing, suggestions, progress/summary and save explanations (no master)
  catkin_add_gtest(test_monitor_commands test/test_monitor_commands.cpp test/test_main.cpp)
  if(TARGET test_monitor_commands)
    target_include_directories(test_monitor_commands PRIVATE src/monitor)
    target_link_libraries(test_monitor_commands ${PROJECT_NAME}_monitor_commands)
  endif()
  # the fault campaign: the core against the simulator's box (loopback bus and UDP), one fault each
  catkin_add_gtest(test_fault_campaign test/test_fault_campaign.cpp test/test_main.cpp TIMEOUT 600)
  if(TARGET test_fault_campaign)
    target_include_directories(test_fault_campaign SYSTEM PRIVATE ${skater_sim_INCLUDE_DIRS})
    target_link_libraries(test_fault_campaign ${PROJECT_NAME}_core ${skater_sim_LIBRARIES})
    target_compile_definitions(test_fault_campaign PRIVATE SKATER_URDF="${SKATER_URDF_PATH}")
  endif()
  # against the simulator in lockstep over the fallback (UDP) transport
  add_rostest(test/driver_sim_udp.test DEPENDENCIES driver)
  # against the simulator's box over SocketCAN vcan0: run by scripts/test.d/driver_vcan.sh
  # (directly where the kernel has vcan, else inside ../shared/tools/in-vcan-vm)
  catkin_add_executable_with_gtest(${PROJECT_NAME}_test_vcan_sim test/test_vcan_sim.cpp test/test_main.cpp)
  if(TARGET ${PROJECT_NAME}_test_vcan_sim)
    target_include_directories(${PROJECT_NAME}_test_vcan_sim SYSTEM PRIVATE ${skater_sim_INCLUDE_DIRS})
    target_link_libraries(${PROJECT_NAME}_test_vcan_sim ${PROJECT_NAME}_core ${skater_sim_LIBRARIES})
    target_compile_definitions(${PROJECT_NAME}_test_vcan_sim PRIVATE SKATER_URDF="${SKATER_URDF_PATH}")
  endif()
endif()
