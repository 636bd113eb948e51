<launch>
  <!-- The simulated rig: skater_sim (rig physics and the interface box) + skater_driver (the
       monitor) on the fallback UDP transport + skater_planner + robot_state_publisher and the
       view helpers; rviz only with rviz:=true (headless by default).
       clock:=lockstep (default): the box advances one 400 us cycle per command frame, the driver
       publishes that simulated time on /clock and the whole graph runs on use_sim_time, so an
       experiment runs as fast as the machine allows and is recorded in simulated time.
       clock:=realtime: everything on the wall clock (watch it live in rviz).
       The UDP ports are arguments so several rigs can run on one machine. -->
  <arg name="mode" default="rig"/>            <!-- rig | memo-ideal (skater_sim doc/sim.md) -->
  <arg name="clock" default="lockstep"/>      <!-- lockstep | realtime -->
  <arg name="seed" default="1"/>
  <arg name="sim_port" default="20110"/>
  <arg name="driver_port" default="20111"/>
  <arg name="rviz" default="false"/>
  <arg name="method" default="sinusoid"/>     <!-- planner method: sinusoid | max_phase | min_effort -->
  <!-- planner speed limits (rad/s, rad/s^2; the driver accepts scripts up to 6 rad/s, 100 rad/s^2).
       Rig physics: faster than the planner's defaults (2, 8): the free joint's Coulomb friction is a
       fixed torque, the arms' reaction torques grow with the acceleration, so fast loops come
       closer to the frictionless prediction (README, "Accuracy"). Memo-ideal: the defaults (slower
       scripts are tracked more closely). -->
  <arg name="max_velocity" default="$(eval 5.0 if mode == 'rig' else 2.0)"/>
  <arg name="max_acceleration" default="$(eval 60.0 if mode == 'rig' else 8.0)"/>
  <!-- friction-aware planning (skater_planner.friction): the planner solves each script against
       the simulator's own free-joint model (friction, stiction, damping, tether, tilt), which the
       sim node publishes under /sim/effective_physics; off: the frictionless geometric planner -->
  <arg name="friction_aware" default="$(eval mode == 'rig')"/>
  <arg name="calibration_file" default=""/>   <!-- "" = nominal pot map until the calibrate service runs -->
  <!-- lockstep runs several times faster than real time: 100 Hz of simulated time keeps every
       subscriber (rosbag, robot_state_publisher) up; the 2500 Hz data is in the saved samples -->
  <arg name="joint_states_rate" default="$(eval 100.0 if clock == 'lockstep' else 250.0)"/>
  <arg name="lockstep" value="$(eval clock == 'lockstep')"/>

  <param name="use_sim_time" value="$(arg lockstep)"/>
  <param name="robot_description" textfile="$(find skater_description)/urdf/skater.urdf"/>

  <node pkg="skater_sim" type="sim" name="sim" output="screen" required="true">
    <param name="mode" value="$(arg mode)"/>
    <param name="clock" value="$(arg clock)"/>
    <param name="transport" value="udp://127.0.0.1:$(arg sim_port)?local=$(arg driver_port)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>

  <node pkg="skater_driver" type="driver" name="skater_driver" output="screen" required="true">
    <rosparam command="load" file="$(find skater_driver)/config/driver.yaml"/>
    <param name="bus" value="udp://127.0.0.1:$(arg driver_port)?local=$(arg sim_port)"/>
    <param name="clock" value="$(arg clock)"/>
    <param name="publish_clock" value="$(arg lockstep)"/>
    <!-- a box answer may come late on a loaded machine: wait up to 2 s (wall) before a miss -->
    <param name="lockstep_timeout" value="2.0"/>
    <param name="calibration_file" value="$(arg calibration_file)"/>
    <param name="joint_states_rate" value="$(arg joint_states_rate)"/>
    <param name="script_topic" value="/planner/script"/>
    <param name="run_on_receive" value="true"/>
  </node>

  <include file="$(find skater_planner)/launch/planner.launch">
    <arg name="load_description" value="false"/>
  </include>
  <param name="planner/method" value="$(arg method)"/>
  <param name="planner/max_velocity" value="$(arg max_velocity)"/>
  <param name="planner/max_acceleration" value="$(arg max_acceleration)"/>
  <param name="planner/friction_source" value="$(eval '/sim/effective_physics' if friction_aware else '')"/>

  <include file="$(find skater_bringup)/launch/view.launch">
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
</launch>
