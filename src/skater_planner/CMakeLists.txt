cmake_minimum_required(VERSION 3.10)
project(skater_planner)

find_package(catkin REQUIRED COMPONENTS skater_description skater_msgs)

catkin_python_setup()

catkin_package(CATKIN_DEPENDS skater_description skater_msgs)

# The body model's step loop in C (friction.BodyModel.simulate, src/body_loop.c), loaded with
# ctypes from the library path; without it the same loop runs in Python. No FMA contraction and
# no sin/cos builtins (no sincos): the Python loop's IEEE operations exactly, bit for bit.
include_directories(${catkin_INCLUDE_DIRS})
add_library(${PROJECT_NAME}_body SHARED src/body_loop.c)
target_compile_options(${PROJECT_NAME}_body PRIVATE -ffp-contract=off -fno-builtin-sin -fno-builtin-cos)
target_link_libraries(${PROJECT_NAME}_body m)
install(TARGETS ${PROJECT_NAME}_body
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

catkin_install_python(PROGRAMS scripts/scripter nodes/planner bench/bench_planner bench/bench_friction bench/bench_cli
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config doc launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS bench/bench_time_optimal  # issue 16 part 4
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # TIMEOUTs (default 60 s): >= 5x the file's idle time in a clean-clone ./scripts/test (issue 13)
  catkin_add_nosetests(test/test_systems.py)
  catkin_add_nosetests(test/test_driver_limits.py)
  catkin_add_nosetests(test/test_reconstruction.py)
  catkin_add_nosetests(test/test_loops.py TIMEOUT 120)
  catkin_add_nosetests(test/test_planner.py TIMEOUT 120)
  catkin_add_nosetests(test/test_sweep.py TIMEOUT 180)
  catkin_add_nosetests(test/test_unicycle.py)
  catkin_add_nosetests(test/test_cli.py TIMEOUT 180)
  catkin_add_nosetests(test/test_friction.py)
  catkin_add_nosetests(test/test_min_effort.py TIMEOUT 240)
  catkin_add_nosetests(test/test_friction_sweep.py TIMEOUT 1200)
  catkin_add_nosetests(test/test_stick_slip_bound.py)
  # issue 16 part 4: IPOPT solves (+90 deg, three loop counts; the sim test +90 and +180 deg)
  catkin_add_nosetests(test/test_time_optimal.py TIMEOUT 900)
  catkin_add_nosetests(test/test_time_optimal_sim.py TIMEOUT 1800)
  add_rostest(test/planner_node.test)
  add_rostest(test/planner_friction.test)
endif()

# ---- 3-D planner (issue 8, memo ch. 5): skater_planner.spatial -- spatial engineer's block ----
catkin_install_python(PROGRAMS bench/bench_spatial nodes/spatial_playback scripts/scripter3d
  scripts/spatial_urdf
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY rviz urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  catkin_add_nosetests(test/spatial/test_so3.py)
  catkin_add_nosetests(test/spatial/test_model.py)
  catkin_add_nosetests(test/spatial/test_satellite.py)
  catkin_add_nosetests(test/spatial/test_general.py TIMEOUT 180)
  catkin_add_nosetests(test/spatial/test_planar_reuse.py)
  catkin_add_nosetests(test/spatial/test_urdf.py)
  catkin_add_nosetests(test/spatial/test_cli.py)
  catkin_add_nosetests(test/spatial/test_playback_params.py)
  add_rostest(test/spatial/spatial_playback.test)
endif()
# ---- end of the 3-D planner block ----
