<launch>
  <!-- Replay a recorded experiment (skater_description/replay.launch: rosbag play - -clock with
       use_sim_time set before any node starts, robot_state_publisher live from the bag's
       /joint_states) plus this package's ghost and heading trail, and rviz with its config. -->
  <arg name="bag" doc="the experiment's bag to play (e.g. build/experiment/experiment.bag)"/>
  <arg name="rate" default="1.0" doc="playback speed factor (rosbag play -r)"/>
  <arg name="rviz" default="true" doc="false: no rviz (headless replay, e.g. for tests)"/>
  <include file="$(find skater_description)/launch/replay.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="rviz" value="false"/>
    <arg name="rsp" value="false"/>
  </include>
  <include file="$(find skater_bringup)/launch/view.launch">
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
</launch>
