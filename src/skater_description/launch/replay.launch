<launch>
  <!-- Replays a recorded experiment: rosbag play with /clock, use_sim_time set before any node
       starts, robot_state_publisher live from the bag's /joint_states, rviz optional.
       rsp:=false leaves robot_state_publisher (and rviz) to the including launch file
       (skater_bringup/replay.launch adds the ghost and trail). -->
  <arg name="bag" doc="the bag to play (an experiment record with /joint_states)"/>
  <arg name="rate" default="1.0" doc="playback speed factor (rosbag play -r)"/>
  <arg name="rviz" default="true" doc="false: no rviz (headless replay)"/>
  <arg name="rsp" default="true" doc="false: leave robot_state_publisher and rviz to the including launch file"/>
  <param name="use_sim_time" value="true"/>
  <include if="$(arg rsp)" file="$(find skater_description)/launch/display.launch">
    <arg name="use_jsp" value="false"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="publish_frequency" value="1000.0"/>
  </include>
  <param unless="$(arg rsp)" name="robot_description" textfile="$(find skater_description)/urdf/skater.urdf"/>
  <node name="rosbag_play" pkg="rosbag" type="play" required="true"
        args="--clock -r $(arg rate) $(arg bag) /tf:=/tf_recorded /tf_static:=/tf_static_recorded"/>
</launch>
