cmake_minimum_required(VERSION 3.10)
project(skater_driver)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS skater_description skater_can roscpp rosbag sensor_msgs skater_msgs
  diagnostic_updater diagnostic_msgs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES skater_driver_core
  CATKIN_DEPENDS skater_description skater_can
  DEPENDS EIGEN3 YAML_CPP
)

# ROS-free core: control law, estimator, scripts, validator, calibration, faults, timing.
add_library(skater_driver_core
  src/sliding_mode.cpp
  src/rig_model.cpp
  src/script.cpp
  src/script_validator.cpp
  src/calibration.cpp
  src/faults.cpp
  src/controller.cpp
  src/rt_loop.cpp
  src/config.cpp
  src/recorder.cpp
  src/box_emulator.cpp
)
target_include_directories(skater_driver_core PUBLIC include)
target_include_directories(skater_driver_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
# the core links only the ROS-free libraries (skater_description_model, skater_can)
target_include_directories(skater_driver_core SYSTEM PUBLIC ${skater_description_INCLUDE_DIRS} ${skater_can_INCLUDE_DIRS})
target_link_libraries(skater_driver_core ${skater_description_LIBRARIES} ${skater_can_LIBRARIES} yaml-cpp Threads::Threads)

# The roscpp node (thin shell) and the monitor command-line program.
add_executable(skater_driver_node src/node/driver_node.cpp)
target_include_directories(skater_driver_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(skater_driver_node skater_driver_core ${catkin_LIBRARIES})
add_dependencies(skater_driver_node ${catkin_EXPORTED_TARGETS})
set_target_properties(skater_driver_node PROPERTIES OUTPUT_NAME driver)
add_executable(skater_driver_monitor src/monitor/monitor.cpp)
target_include_directories(skater_driver_monitor SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(skater_driver_monitor ${catkin_LIBRARIES} yaml-cpp)
add_dependencies(skater_driver_monitor ${catkin_EXPORTED_TARGETS})
set_target_properties(skater_driver_monitor PROPERTIES OUTPUT_NAME monitor)
# Real-time benchmark: bare clock_nanosleep floor vs the driver's loop against a box emulation.
add_executable(skater_driver_jitter_bench bench/jitter_bench.cpp)
target_link_libraries(skater_driver_jitter_bench skater_driver_core)
get_filename_component(SKATER_URDF_PATH "${CMAKE_CURRENT_SOURCE_DIR}/../skater_description/urdf/skater.urdf" ABSOLUTE)
target_compile_definitions(skater_driver_jitter_bench PRIVATE SKATER_URDF="${SKATER_URDF_PATH}")
set_target_properties(skater_driver_jitter_bench PROPERTIES OUTPUT_NAME jitter_bench)
target_compile_options(skater_driver_core PRIVATE -Wall -Wextra)

install(TARGETS skater_driver_core skater_driver_node skater_driver_monitor skater_driver_jitter_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/skater_driver/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY doc config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/benchmark_jitter DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  get_filename_component(SKATER_URDF "${CMAKE_CURRENT_SOURCE_DIR}/../skater_description/urdf/skater.urdf" ABSOLUTE)
  find_package(rostest REQUIRED)
  add_rostest(test/driver_sim_udp.test DEPENDENCIES skater_driver_node)
  foreach(t sliding_mode rig_model velocity_estimator script script_validator calibration faults spsc_timing
    controller config rt_loop)
    catkin_add_gtest(test_${t} test/test_${t}.cpp test/test_main.cpp)
    if(TARGET test_${t})
      target_link_libraries(test_${t} skater_driver_core)
      target_compile_definitions(test_${t} PRIVATE SKATER_URDF="${SKATER_URDF}")
    endif()
  endforeach()
endif()
