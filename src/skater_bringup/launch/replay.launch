<launch>
  <!-- Replay a recorded experiment (skater_description/replay.launch: rosbag play - -clock with
       use_sim_time set before any node starts, robot_state_publisher live from the bag's
       /joint_states) plus this package's ghost and heading trail, and rviz with its config.
       It refuses to start beside a live rig: replay_guard runs while roslaunch reads this file,
       before any node starts, and stops the launch (naming what it found) when the master already
       has /skater_driver, a node of the names below, or a publisher of /joint_states or /clock
       (the master would shut the live nodes of the same names down, and the topics would get two
       publishers). Stop the live graph first, or replay on a master of its own (README). -->
  <arg name="bag" doc="the experiment's bag to play (e.g. build/experiment/experiment.bag)"/>
  <arg name="rate" default="1.0" doc="playback speed factor (rosbag play -r)"/>
  <arg name="rviz" default="true" doc="false: no rviz (headless replay, e.g. for tests)"/>
  <arg name="refuse_beside_live" default="true"
       doc="false: skip the check for a live rig on the master (two publishers of /joint_states and /clock then, and the live nodes of the replay's names shut down)"/>
  <!-- the nodes this file starts (skater_description's replay.launch, view.launch) -->
  <arg name="replay_nodes" value="$(eval '/rosbag_play /robot_state_publisher /desired/robot_state_publisher /view_helpers' + (' /rviz' if rviz else ''))"/>
  <param if="$(arg refuse_beside_live)" name="replay_guard/checked"
         command="rosrun skater_bringup replay_guard --nodes $(arg replay_nodes) --topics /joint_states /clock --live-nodes /skater_driver"/>
  <include file="$(find skater_description)/launch/replay.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="rviz" value="false"/>
    <arg name="rsp" value="false"/>
  </include>
  <include file="$(find skater_bringup)/launch/view.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="load_description" value="false"/>
  </include>
</launch>
