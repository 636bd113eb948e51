<launch>
  <!-- Replays a recorded experiment: rosbag play with /clock, use_sim_time set before any node
       starts, robot_state_publisher live from the bag's /joint_states, rviz optional. -->
  <arg name="bag"/>
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="true"/>
  <param name="use_sim_time" value="true"/>
  <include file="$(find skater_description)/launch/display.launch">
    <arg name="use_jsp" value="false"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="publish_frequency" value="1000.0"/>
  </include>
  <node name="rosbag_play" pkg="rosbag" type="play" required="true"
        args="--clock -r $(arg rate) $(arg bag) /tf:=/tf_recorded /tf_static:=/tf_static_recorded"/>
</launch>
