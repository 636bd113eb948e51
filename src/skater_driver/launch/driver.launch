<launch>
  <!-- skater_driver (the monitor), node /skater_driver, with the shipped config/driver.yaml, on a
       bus: the real rig (bus:=can0) or the simulator (its UDP pair, or loopback://NAME in one
       process with it: manager). One definition: skater_bringup's sim_rig.launch and
       real_rig.launch include this file, and the README's by-hand path starts it on its own.
       Arguments: roslaunch -\-ros-args skater_driver driver.launch -->
  <arg name="bus" default="udp://127.0.0.1:20001?local=20000" doc="CAN bus: a SocketCAN interface (can0, vcan0), the simulator's UDP pair udp://HOST:PORT?local=PORT, or loopback://NAME (the sim in the same manager)"/>
  <arg name="clock" default="realtime" doc="realtime | lockstep (the simulator in lockstep only)"/>
  <arg name="calibration_file" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/skater_calibration.yaml')"
       doc="potentiometer calibration: loaded at start if it exists, written by the calibrate service (default under ROS_HOME, else ~/.ros); none = nominal pot map, calibrate does not save"/>
  <arg name="load_description" default="true" doc="true: set robot_description from skater_description's URDF (false: already set)"/>
  <arg name="manager" default="none"
       doc="none: the driver in its own process (node skater_driver/driver) | NAME: the nodelet skater_driver/Driver loaded into the running nodelet manager NAME"/>
  <arg name="gated" default="$(eval clock == 'lockstep')"
       doc="lockstep only: the gated clock - simulated time stands still until a client (the experiment) asks for it through ~advance (doc/driver.md); the planner then needs wait_for_execution:=false"/>
  <arg name="publish_clock" default="$(eval clock == 'lockstep')"
       doc="lockstep only: the loop's simulated time on /clock (the rest of the graph on use_sim_time, set before any node starts)"/>
  <!-- lockstep runs 20-50x faster than real time: 20 Hz of simulated time (1000 messages per wall
       second at 50x) keeps every subscriber (rosbag, robot_state_publisher, the Python nodes) up;
       the 2500 Hz data is in the saved samples (save_data) -->
  <arg name="joint_states_rate" default="$(eval 20.0 if clock == 'lockstep' else 250.0)"
       doc="/joint_states (and lockstep /clock) rate [Hz of loop time]; default 20 in lockstep, 250 in realtime (all 2500 Hz samples are in save_data's bag)"/>
  <arg name="controller_state_rate" default="$(eval 10.0 if clock == 'lockstep' else 50.0)"
       doc="~controller_state rate [Hz of loop time]; default 10 in lockstep, 50 in realtime"/>
  <!-- a box answer may come late on a loaded machine: wait up to 2 s (wall) before a miss; gated,
       the clock stands still between advances, so a long wait is no stall -->
  <arg name="lockstep_timeout" default="$(eval 30.0 if gated and clock == 'lockstep' else 2.0)"
       doc="lockstep only: wall seconds to wait for the box's answer before counting it missing; default 30 gated, 2 otherwise"/>
  <param if="$(arg load_description)" name="robot_description"
         textfile="$(find skater_description)/urdf/skater.urdf"/>
  <group ns="skater_driver">
    <rosparam command="load" file="$(find skater_driver)/config/driver.yaml"/>
    <param name="bus" value="$(arg bus)"/>
    <param name="clock" value="$(arg clock)"/>
    <param name="calibration_file" value="$(eval '' if calibration_file in ('', 'none') else calibration_file)"/>
    <param name="joint_states_rate" value="$(arg joint_states_rate)"/>
    <param name="controller_state_rate" value="$(arg controller_state_rate)"/>
    <group if="$(eval clock == 'lockstep')">
      <param name="publish_clock" value="$(arg publish_clock)"/>
      <param name="lockstep_timeout" value="$(arg lockstep_timeout)"/>
      <param name="lockstep_gated" value="$(arg gated)"/>
    </group>
  </group>
  <node if="$(eval manager == 'none')" pkg="skater_driver" type="driver" name="skater_driver" output="screen" required="true"/>
  <node unless="$(eval manager == 'none')" pkg="nodelet" type="nodelet" name="skater_driver"
        args="load skater_driver/Driver $(arg manager)" output="screen" required="true"/>
</launch>
