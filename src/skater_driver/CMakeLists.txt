cmake_minimum_required(VERSION 3.10)
project(skater_driver)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS skater_description)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES skater_driver_core
  CATKIN_DEPENDS skater_description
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
)
target_include_directories(skater_driver_core PUBLIC include)
target_include_directories(skater_driver_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
target_link_libraries(skater_driver_core ${catkin_LIBRARIES} yaml-cpp Threads::Threads)
target_compile_options(skater_driver_core PRIVATE -Wall -Wextra)

install(TARGETS skater_driver_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/skater_driver/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY doc config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  get_filename_component(SKATER_URDF "${CMAKE_CURRENT_SOURCE_DIR}/../skater_description/urdf/skater.urdf" ABSOLUTE)
  foreach(t sliding_mode rig_model velocity_estimator script script_validator calibration faults spsc_timing)
    catkin_add_gtest(test_${t} test/test_${t}.cpp test/test_main.cpp)
    if(TARGET test_${t})
      target_link_libraries(test_${t} skater_driver_core)
      target_compile_definitions(test_${t} PRIVATE SKATER_URDF="${SKATER_URDF}")
    endif()
  endforeach()
endif()
