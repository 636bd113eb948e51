cmake_minimum_required(VERSION 3.10)
project(skater_description)

find_package(catkin REQUIRED)
find_package(urdfdom REQUIRED)

catkin_python_setup()

# Pinned pure-Python PyPI dependencies live in <workspace>/.deps/python (scripts/pydeps.sh).
get_filename_component(SKATER_PYDEPS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../.deps/python" ABSOLUTE)
catkin_add_env_hooks(10.skater_pydeps SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)

catkin_package()

catkin_install_python(PROGRAMS scripts/model_info
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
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
  catkin_add_nosetests(test/test_model.py)
  catkin_add_nosetests(test/test_memo_k.py)
  add_rostest(test/display_tf.test)
endif()
