<launch>
  <!-- skater_driver (the monitor) on a bus: real rig (bus:=can0) or the simulator's UDP pair. -->
  <arg name="bus" default="udp://127.0.0.1:20001?local=20000"/>
  <arg name="clock" default="realtime"/>            <!-- realtime | lockstep (simulator) -->
  <arg name="calibration_file" default="$(env HOME)/.ros/skater_calibration.yaml"/>
  <arg name="load_description" default="true"/>
  <param if="$(arg load_description)" name="robot_description"
         textfile="$(find skater_description)/urdf/skater.urdf"/>
  <node pkg="skater_driver" type="driver" name="skater_driver" output="screen" required="true">
    <rosparam command="load" file="$(find skater_driver)/config/driver.yaml"/>
    <param name="bus" value="$(arg bus)"/>
    <param name="clock" value="$(arg clock)"/>
    <param name="calibration_file" value="$(arg calibration_file)"/>
  </node>
</launch>
