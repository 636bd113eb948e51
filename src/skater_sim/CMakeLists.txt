cmake_minimum_required(VERSION 3.10)
project(skater_sim)

find_package(catkin REQUIRED COMPONENTS skater_description skater_can skater_msgs roscpp roslib tf2_ros geometry_msgs)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES skater_sim_physics skater_sim_box
  CATKIN_DEPENDS skater_description skater_can skater_msgs roscpp roslib tf2_ros geometry_msgs
  DEPENDS EIGEN3)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# ROS-free physics core: dynamics, integrator, motors, sensors.
add_library(skater_sim_physics src/physics.cpp src/sensors.cpp)
target_include_directories(skater_sim_physics PUBLIC include)
# (links only the ROS-free skater_description_model; no roscpp in the core)
target_include_directories(skater_sim_physics SYSTEM PUBLIC ${skater_description_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(skater_sim_physics ${skater_description_LIBRARIES})
add_dependencies(skater_sim_physics ${catkin_EXPORTED_TARGETS})

# ROS-free interface box on the skater_can protocol: box core and its bus loop thread.
add_library(skater_sim_box src/box.cpp src/box_runner.cpp src/node_config.cpp)
target_include_directories(skater_sim_box SYSTEM PUBLIC ${skater_can_INCLUDE_DIRS})
target_link_libraries(skater_sim_box skater_sim_physics ${skater_can_LIBRARIES} pthread)
add_dependencies(skater_sim_box ${catkin_EXPORTED_TARGETS})

# The node: rosrun skater_sim sim
add_executable(sim src/sim_node.cpp)
target_include_directories(sim SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(sim skater_sim_box ${catkin_LIBRARIES})
add_dependencies(sim ${catkin_EXPORTED_TARGETS})

# Benchmark (prints figures): scripts/bench_sim runs it.
add_executable(sim_bench tools/sim_bench.cpp)
target_link_libraries(sim_bench skater_sim_box)

install(TARGETS sim sim_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS skater_sim_physics skater_sim_box
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  get_filename_component(SKATER_URDF_PATH "${CMAKE_CURRENT_SOURCE_DIR}/../skater_description/urdf/skater.urdf" ABSOLUTE)
  foreach(t test_physics test_friction_stops test_sensors)
    catkin_add_gtest(${t} test/${t}.cpp)
    if(TARGET ${t})
      target_link_libraries(${t} skater_sim_physics)
      target_compile_definitions(${t} PRIVATE SKATER_URDF="${SKATER_URDF_PATH}")
    endif()
  endforeach()
  foreach(t test_box test_node_config)
    catkin_add_gtest(${t} test/${t}.cpp)
    if(TARGET ${t})
      target_link_libraries(${t} skater_sim_box)
      target_compile_definitions(${t} PRIVATE SKATER_URDF="${SKATER_URDF_PATH}")
    endif()
  endforeach()
  # the node on the fallback (UDP) transport with a test client
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_sim_node test/sim_udp.test test/test_sim_node.cpp)
  target_include_directories(test_sim_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_sim_node skater_sim_box ${catkin_LIBRARIES})
  add_dependencies(test_sim_node sim ${catkin_EXPORTED_TARGETS})
endif()
