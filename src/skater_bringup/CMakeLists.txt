cmake_minimum_required(VERSION 3.10)
project(skater_bringup)

find_package(catkin REQUIRED)

catkin_python_setup()

catkin_package()

catkin_install_python(PROGRAMS nodes/experiment nodes/view_helpers nodes/live_view scripts/plot_experiment scripts/identify_friction
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch rviz
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_nosetests(test/test_experiment_core.py)
endif()
