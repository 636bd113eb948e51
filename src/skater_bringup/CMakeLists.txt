cmake_minimum_required(VERSION 3.10)
project(skater_bringup)

find_package(catkin REQUIRED)

catkin_python_setup()

catkin_package()

catkin_install_python(PROGRAMS nodes/experiment nodes/view_helpers nodes/live_view scripts/plot_experiment scripts/identify_friction scripts/replay_guard
  scripts/rosdiagnostic
  bench/bench_measured_arms
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch rviz
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_nosetests(test/test_experiment_core.py)
  # the fault-name table of live_view against skater_driver's faults.h/faults.cpp (parsed)
  catkin_add_nosetests(test/test_faults_table.py)
  # replay.launch's live-rig rule (ROS-free) and the replay_guard script against a master of its own
  catkin_add_nosetests(test/test_graph_check.py TIMEOUT 120)
  # every launch file parses and names existing packages/nodes (default args; real_rig also with
  # a friction file, the group that is off by default; replay needs a bag name, not the bag)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/sim_rig.launch)
  roslaunch_add_file_check(launch/sim_rig.launch mode:=memo-ideal)
  roslaunch_add_file_check(launch/view.launch)
  roslaunch_add_file_check(launch/real_rig.launch)
  roslaunch_add_file_check(launch/real_rig.launch friction_file:=${CMAKE_CURRENT_SOURCE_DIR}/test/friction_example.yaml)
  # (without the live-rig check: it asks whatever master ROS_MASTER_URI names, test_graph_check.py
  # and tests/test/test_readme_by_hand.py test it)
  roslaunch_add_file_check(launch/replay.launch bag:=experiment.bag refuse_beside_live:=false)
endif()
