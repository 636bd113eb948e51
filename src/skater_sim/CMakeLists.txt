cmake_minimum_required(VERSION 3.10)
project(skater_sim)

find_package(catkin REQUIRED COMPONENTS skater_description skater_can)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES skater_sim_physics skater_sim_box
  CATKIN_DEPENDS skater_description skater_can
  DEPENDS EIGEN3)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# ROS-free physics core: dynamics, integrator, motors, sensors.
add_library(skater_sim_physics src/physics.cpp src/sensors.cpp)
target_include_directories(skater_sim_physics PUBLIC include)
target_include_directories(skater_sim_physics SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(skater_sim_physics ${catkin_LIBRARIES})
add_dependencies(skater_sim_physics ${catkin_EXPORTED_TARGETS})

# ROS-free interface box on the skater_can protocol: box core and its bus loop thread.
add_library(skater_sim_box src/box.cpp src/box_runner.cpp)
target_link_libraries(skater_sim_box skater_sim_physics ${catkin_LIBRARIES} pthread)
add_dependencies(skater_sim_box ${catkin_EXPORTED_TARGETS})

# Benchmark (prints figures): scripts/bench_sim runs it.
add_executable(sim_bench tools/sim_bench.cpp)
target_link_libraries(sim_bench skater_sim_box)

install(TARGETS skater_sim_physics skater_sim_box sim_bench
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
  catkin_add_gtest(test_box test/test_box.cpp)
  if(TARGET test_box)
    target_link_libraries(test_box skater_sim_box)
    target_compile_definitions(test_box PRIVATE SKATER_URDF="${SKATER_URDF_PATH}")
  endif()
endif()
