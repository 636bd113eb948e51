cmake_minimum_required(VERSION 3.10)
project(skater_tests)
find_package(catkin REQUIRED)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # A synthetic experiment bag for the replay tests, made at build time.
  set(REPLAY_BAG ${CMAKE_CURRENT_BINARY_DIR}/replay_fixture.bag)
  add_custom_command(OUTPUT ${REPLAY_BAG}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/make_replay_bag.py ${REPLAY_BAG} 60
    DEPENDS scripts/make_replay_bag.py
    COMMENT "${PROJECT_NAME}: writing the replay fixture bag")
  add_custom_target(${PROJECT_NAME}_replay_bag ALL DEPENDS ${REPLAY_BAG})

  # what skater_msgs adds (enum mirrors, the raw cycle offset, k_ij names and modes, plan methods;
  # the time_optimal plan among them is IPOPT solves: longer than the 60 s default)
  catkin_add_nosetests(test/test_msg_conventions.py TIMEOUT 600)
  add_rostest(test/replay_tf.test ARGS bag:=${REPLAY_BAG} DEPENDENCIES ${PROJECT_NAME}_replay_bag)
  add_rostest(test/replay_rviz.test ARGS bag:=${REPLAY_BAG} DEPENDENCIES ${PROJECT_NAME}_replay_bag)
  # issue 7, end to end (skater_bringup): lockstep experiments against the simulator, /joint_states
  # rate in real time, skater_bringup's replay + rviz config under Xvfb
  add_rostest(test/e2e_memo_ideal.test)
  add_rostest(test/e2e_rig.test)
  add_rostest(test/joint_states_hz.test)
  # issue 13: a gated-lockstep experiment run twice (idle, both cores saturated) is identical;
  # it starts its own masters on free ports
  catkin_add_nosetests(test/test_repro.py TIMEOUT 900 DEPENDENCIES driver sim)
  catkin_add_nosetests(test/test_friction_model.py DEPENDENCIES sim_prescribed)
  # issue 15: every shipped launch file's arguments documented (roslaunch --ros-args, no master)
  catkin_add_nosetests(test/test_launch_args.py TIMEOUT 180)  # >= 5x its idle 30 s
  # issue 15: the README's by-hand path run as written (its own master, ports, ROS_HOME)
  catkin_add_nosetests(test/test_readme_by_hand.py TIMEOUT 900 DEPENDENCIES driver sim)
  # issue 15: the README's two-machine split on 127.0.0.1 (rig) and 127.0.0.2 (operator)
  catkin_add_nosetests(test/test_two_hosts.py TIMEOUT 600 DEPENDENCIES driver sim)
  # issue 14: the documented start-up refusals (sim/driver on loopback:// outside their use, the
  # driver nodelet's 60 s wait for its box), each on a master of its own
  catkin_add_nosetests(test/test_startup_refusals.py TIMEOUT 600 DEPENDENCIES driver sim skater_driver_nodelet)
  # issue 15: every node answers --help without a master
  catkin_add_nosetests(test/test_node_help.py DEPENDENCIES driver sim monitor)
  # issue 15: the rig's health on /diagnostics_agg (skater_bringup analyzers) and rosdiagnostic
  add_rostest(test/diagnostics.test)
  add_rostest(test/replay_rviz_bringup.test ARGS bag:=${REPLAY_BAG} DEPENDENCIES ${PROJECT_NAME}_replay_bag)
endif()
