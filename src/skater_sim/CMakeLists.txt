cmake_minimum_required(VERSION 3.10)
project(skater_sim)

find_package(catkin REQUIRED COMPONENTS geometry_msgs nodelet pluginlib roscpp roslib skater_can skater_description skater_msgs skater_params tf2_ros)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_physics ${PROJECT_NAME}_box
  CATKIN_DEPENDS geometry_msgs nodelet pluginlib roscpp roslib skater_can skater_description skater_msgs skater_params tf2_ros
  DEPENDS EIGEN3)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include_directories(include SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# ROS-free physics core: dynamics, integrator, motors, sensors. Links only the ROS-free
# skater_description_model (no roscpp in the core).
add_library(${PROJECT_NAME}_physics src/physics.cpp src/sensors.cpp)
target_link_libraries(${PROJECT_NAME}_physics ${skater_description_LIBRARIES})
add_dependencies(${PROJECT_NAME}_physics ${catkin_EXPORTED_TARGETS})

# ROS-free interface box on the skater_can protocol: box core, its bus loop thread, the node's
# parameter loader.
add_library(${PROJECT_NAME}_box src/box.cpp src/box_runner.cpp src/node_config.cpp)
target_link_libraries(${PROJECT_NAME}_box ${PROJECT_NAME}_physics ${skater_can_LIBRARIES} ${skater_params_LIBRARIES} pthread)
add_dependencies(${PROJECT_NAME}_box ${catkin_EXPORTED_TARGETS})

# The ROS shell (src/node/sim_node.h), once, for the node (rosrun skater_sim sim) and the
# nodelet skater_sim/Sim (nodelet_plugins.xml: the in-process lockstep rig beside the driver)
add_library(${PROJECT_NAME}_node src/node/sim_node.cpp)
target_link_libraries(${PROJECT_NAME}_node ${PROJECT_NAME}_box ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_node ${catkin_EXPORTED_TARGETS})
add_executable(sim src/node/sim_main.cpp)
target_link_libraries(sim ${PROJECT_NAME}_node)
add_library(${PROJECT_NAME}_nodelet src/node/sim_nodelet.cpp)
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_node ${catkin_LIBRARIES})

# Benchmark (prints figures): scripts/bench_sim runs it.
add_executable(sim_bench tools/sim_bench.cpp)
target_link_libraries(sim_bench ${PROJECT_NAME}_box)

# The free joint under prescribed arm motions (cross-checks of other rig models).
add_executable(sim_prescribed tools/sim_prescribed.cpp)
target_link_libraries(sim_prescribed ${PROJECT_NAME}_box)

install(TARGETS sim sim_bench sim_prescribed
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ${PROJECT_NAME}_box ${PROJECT_NAME}_node ${PROJECT_NAME}_nodelet ${PROJECT_NAME}_physics
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY doc launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/bench_sim
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  get_filename_component(SKATER_URDF_PATH "${CMAKE_CURRENT_SOURCE_DIR}/../skater_description/urdf/skater.urdf" ABSOLUTE)
  foreach(t test_physics test_friction_stops test_sensors)
    catkin_add_gtest(${t} test/${t}.cpp)
    if(TARGET ${t})
      target_link_libraries(${t} ${PROJECT_NAME}_physics)
      target_compile_definitions(${t} PRIVATE SKATER_URDF="${SKATER_URDF_PATH}")
    endif()
  endforeach()
  foreach(t test_box test_node_config)
    catkin_add_gtest(${t} test/${t}.cpp)
    if(TARGET ${t})
      target_link_libraries(${t} ${PROJECT_NAME}_box)
      target_compile_definitions(${t} PRIVATE SKATER_URDF="${SKATER_URDF_PATH}")
    endif()
  endforeach()
  # the box on a real vcan0: built here, run by scripts/test.d/sim_vcan.sh (directly or in the VM)
  catkin_add_executable_with_gtest(${PROJECT_NAME}_test_box_vcan test/test_box_vcan.cpp)
  if(TARGET ${PROJECT_NAME}_test_box_vcan)
    target_link_libraries(${PROJECT_NAME}_test_box_vcan ${PROJECT_NAME}_box)
    target_compile_definitions(${PROJECT_NAME}_test_box_vcan PRIVATE SKATER_URDF="${SKATER_URDF_PATH}")
  endif()
  # the node on the fallback (cannelloni UDP) transport with a test client
  add_rostest_gtest(test_sim_node test/sim_udp.test test/test_sim_node.cpp)
  target_link_libraries(test_sim_node ${PROJECT_NAME}_box ${catkin_LIBRARIES})
  add_dependencies(test_sim_node sim ${catkin_EXPORTED_TARGETS})
endif()
