<launch>
  <!-- skater_driver (the monitor) on a bus: real rig (bus:=can0) or the simulator's UDP pair. -->
  <arg name="bus" default="udp://127.0.0.1:20001?local=20000" doc="CAN bus: a SocketCAN interface (can0, vcan0) or the simulator's UDP pair udp://HOST:PORT?local=PORT"/>
  <arg name="clock" default="realtime" doc="realtime | lockstep (the simulator in lockstep only)"/>
  <arg name="calibration_file" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/skater_calibration.yaml')"
       doc="potentiometer calibration: loaded at start if it exists, written by the calibrate service (default under ROS_HOME, else ~/.ros); none = nominal pot map, calibrate does not save"/>
  <arg name="load_description" default="true" doc="true: set robot_description from skater_description's URDF (false: already set)"/>
  <param if="$(arg load_description)" name="robot_description"
         textfile="$(find skater_description)/urdf/skater.urdf"/>
  <node pkg="skater_driver" type="driver" name="skater_driver" output="screen" required="true">
    <rosparam command="load" file="$(find skater_driver)/config/driver.yaml"/>
    <param name="bus" value="$(arg bus)"/>
    <param name="clock" value="$(arg clock)"/>
    <param name="calibration_file" value="$(eval '' if calibration_file in ('', 'none') else calibration_file)"/>
  </node>
</launch>
