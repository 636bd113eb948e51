cmake_minimum_required(VERSION 3.10)
project(skater_can)

find_package(catkin REQUIRED)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The ROS-free library: protocol codec + bus layer. No roscpp.
add_library(${PROJECT_NAME}
  src/box_protocol.cpp src/bus.cpp src/candump_log.cpp src/codec.cpp src/frame.cpp src/loopback_bus.cpp
  src/os_util.cpp src/signals.cpp src/socketcan_bus.cpp src/udp_bus.cpp)
target_include_directories(${PROJECT_NAME} PUBLIC include)
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(${PROJECT_NAME} ${CMAKE_THREAD_LIBS_INIT})

# Tools: golden-vector emitter/checker (cantools cross-check) and the benchmark.
add_executable(${PROJECT_NAME}_golden tools/golden.cpp)
target_link_libraries(${PROJECT_NAME}_golden ${PROJECT_NAME})
add_executable(${PROJECT_NAME}_bench tools/bench.cpp)
target_link_libraries(${PROJECT_NAME}_bench ${PROJECT_NAME})

install(TARGETS ${PROJECT_NAME} ${PROJECT_NAME}_bench ${PROJECT_NAME}_golden
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/cantools_crosscheck.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY dbc doc
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test_codec test/test_codec.cpp)
  target_link_libraries(${PROJECT_NAME}_test_codec ${PROJECT_NAME})
  target_compile_definitions(${PROJECT_NAME}_test_codec PRIVATE
    SKATER_CAN_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/test/golden_vectors.txt"
    SKATER_CAN_DBC="${CMAKE_CURRENT_SOURCE_DIR}/dbc/skater_box.dbc")
  catkin_add_gtest(${PROJECT_NAME}_test_protocol_rules test/test_protocol_rules.cpp)
  target_link_libraries(${PROJECT_NAME}_test_protocol_rules ${PROJECT_NAME})
  catkin_add_gtest(${PROJECT_NAME}_test_bus test/test_bus.cpp)
  target_link_libraries(${PROJECT_NAME}_test_bus ${PROJECT_NAME})
  # SocketCAN suite: needs a kernel with vcan. Built here, run by scripts/test.d/can_vcan.sh
  # (directly where vcan exists, else inside ../shared/tools/in-vcan-vm).
  catkin_add_executable_with_gtest(${PROJECT_NAME}_test_socketcan test/test_socketcan.cpp)
  if(TARGET ${PROJECT_NAME}_test_socketcan)
    target_link_libraries(${PROJECT_NAME}_test_socketcan ${PROJECT_NAME})
  endif()
endif()
