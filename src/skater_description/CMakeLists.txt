cmake_minimum_required(VERSION 3.10)
project(skater_description)

find_package(catkin REQUIRED)
find_package(urdfdom REQUIRED)
find_package(Eigen3 REQUIRED)

catkin_python_setup()

# Pinned pure-Python PyPI dependencies live in <workspace>/.deps/python (scripts/pydeps.sh).
get_filename_component(SKATER_PYDEPS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../.deps/python" ABSOLUTE)
catkin_add_env_hooks(10.skater_pydeps SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)

# config/rig_physics.yaml (the rig physics outside the URDF, read by Python) becomes a C++ table
# for skater_sim at configure time (include/<pkg>/rig_physics_table.h, generated, git-ignored);
# editing the YAML re-runs CMake.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/config/rig_physics.yaml
  ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gen_rig_physics_header
  ${CMAKE_CURRENT_SOURCE_DIR}/src/${PROJECT_NAME}/rig_physics.py)
execute_process(COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gen_rig_physics_header
    ${CMAKE_CURRENT_SOURCE_DIR}/config/rig_physics.yaml
    ${CMAKE_CURRENT_SOURCE_DIR}/include/${PROJECT_NAME}/rig_physics_table.h
  RESULT_VARIABLE SKATER_GEN_RC)
if(NOT SKATER_GEN_RC EQUAL 0)
  message(FATAL_ERROR "config/rig_physics.yaml could not be turned into rig_physics_table.h (see above)")
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_model
  DEPENDS EIGEN3 urdfdom)

# ROS-free C++ twin of skater_description.model (urdfdom + Eigen), used by skater_sim/driver.
include_directories(include SYSTEM ${EIGEN3_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
add_library(${PROJECT_NAME}_model src/motor.cpp src/planar_model.cpp src/rig_dynamics.cpp src/rig_physics.cpp)
target_link_libraries(${PROJECT_NAME}_model ${urdfdom_LIBRARIES})
target_compile_features(${PROJECT_NAME}_model PUBLIC cxx_std_17)

catkin_install_python(PROGRAMS scripts/model_info
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ${PROJECT_NAME}_model
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config doc launch rviz urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_urdfdom test/test_urdfdom.cpp)
  if(TARGET test_urdfdom)
    target_include_directories(test_urdfdom PRIVATE ${urdfdom_INCLUDE_DIRS})
    target_link_libraries(test_urdfdom ${urdfdom_LIBRARIES})
    target_compile_definitions(test_urdfdom PRIVATE
      SKATER_URDF="${CMAKE_CURRENT_SOURCE_DIR}/urdf/skater.urdf")
  endif()
  catkin_add_gtest(test_planar_model test/test_planar_model.cpp)
  if(TARGET test_planar_model)
    target_link_libraries(test_planar_model ${PROJECT_NAME}_model)
    target_compile_definitions(test_planar_model PRIVATE
      SKATER_URDF="${CMAKE_CURRENT_SOURCE_DIR}/urdf/skater.urdf"
      SKATER_DESCRIPTION_PYSRC="${CMAKE_CURRENT_SOURCE_DIR}/src"
      SKATER_PYDEPS="${SKATER_PYDEPS_DIR}"
      SKATER_PRINT_MODEL="${CMAKE_CURRENT_SOURCE_DIR}/test/print_model.py")
  endif()
  catkin_add_gtest(test_rig_dynamics test/test_rig_dynamics.cpp)
  if(TARGET test_rig_dynamics)
    target_link_libraries(test_rig_dynamics ${PROJECT_NAME}_model)
    target_compile_definitions(test_rig_dynamics PRIVATE
      SKATER_URDF="${CMAKE_CURRENT_SOURCE_DIR}/urdf/skater.urdf")
  endif()
  catkin_add_nosetests(test/test_model.py)
  # the C++ model's printer for the cross-language test over random URDFs (installed beside the
  # model's tools, so that the test can check an install space too)
  add_executable(print_planar_model test/print_planar_model.cpp)
  target_link_libraries(print_planar_model ${PROJECT_NAME}_model)
  set_target_properties(print_planar_model PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS print_planar_model RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  catkin_add_nosetests(test/test_model_crosslang.py DEPENDENCIES print_planar_model)
  catkin_add_nosetests(test/test_memo_k.py)
  catkin_add_nosetests(test/test_rig_physics.py)
  add_rostest(test/display_tf.test)
endif()
