<launch>
  <!-- Example Satellite 1 (memo App. B) playing a planned 3-D manoeuvre (memo ch. 5) in rviz:
       spatial_playback publishes /joint_states (six shoulder joints) and the tf world -> sat_body;
       robot_state_publisher does the rest. No driver, no simulator.
       trajectory:=FILE plays `scripter3d general -\-out FILE`; empty plans a random one (seed).
       rviz:=false runs headless (used by the rostest). -->
  <arg name="trajectory" default="random" doc="trajectory file written by scripter3d general (out option); random = plan a random manoeuvre from seed"/>
  <arg name="seed" default="1" doc="random seed of the planned manoeuvre when trajectory is random"/>
  <arg name="speedup" default="10.0" doc="playback speed factor"/>
  <arg name="rviz" default="true" doc="false: headless (used by the rostest)"/>
  <arg name="rviz_config" default="$(find skater_planner)/rviz/spatial_satellite.rviz" doc="rviz config file"/>

  <param name="robot_description" textfile="$(find skater_planner)/urdf/spatial_example_satellite_1.urdf"/>

  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
    <param name="publish_frequency" value="100.0"/>  <!-- above ~rate: every joint state is published -->
  </node>

  <node name="spatial_playback" pkg="skater_planner" type="spatial_playback" output="screen">
    <param name="trajectory" value="$(eval '' if trajectory in ('', 'random') else trajectory)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="speedup" value="$(arg speedup)"/>
    <param name="rate" value="30.0"/>
    <param name="frame_id" value="world"/>
    <param name="child_frame" value="sat_body"/>
  </node>

  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(arg rviz_config)"/>
</launch>
