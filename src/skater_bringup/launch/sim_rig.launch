<launch>
  <!-- The simulated rig: skater_sim (rig physics and the interface box) + skater_driver (the
       monitor) + skater_planner + robot_state_publisher and the view helpers; rviz only with
       rviz:=true (headless by default). The box and the driver speak the CAN protocol over
       transport:=in_process (lockstep default: both nodelets in the manager /rig, the box steps
       inside the driver's Command send) or transport:=udp (the fallback UDP pair, two processes;
       real time always).
       clock:=lockstep (default): the box advances one 400 us cycle per command frame, the driver
       publishes that simulated time on /clock and the whole graph runs on use_sim_time, so an
       experiment runs as fast as the machine allows and is recorded in simulated time.
       clock:=realtime: everything on the wall clock (watch it live in rviz).
       The UDP ports are arguments so several rigs can run on one machine.
       part:=rig / part:=operator split the graph over two hosts (README "Two machines").
       Arguments: roslaunch -\-ros-args skater_bringup sim_rig.launch -->
  <arg name="mode" default="rig" doc="simulated physics: rig (friction, stiction, tether; the real rig's) | memo-ideal (the memo's frictionless model), skater_sim doc/sim.md"/>
  <arg name="clock" default="lockstep"
       doc="lockstep: one 400 us box cycle per command frame, simulated time on /clock, as fast as the machine allows | realtime: the wall clock"/>
  <arg name="seed" default="1" doc="random seed of the simulator (skater_sim doc/sim.md)"/>
  <arg name="sim_port" default="20110" doc="UDP port of the simulator's end of the CAN link (change both ports to run several rigs)"/>
  <arg name="driver_port" default="20111" doc="UDP port of the driver's end of the CAN link"/>
  <arg name="rviz" default="false" doc="true: open rviz with skater_bringup's config (needs a display)"/>
  <arg name="method" default="max_phase" doc="planner method: max_phase (the most phase per loop) | sinusoid (the memo's circles) | min_effort"/>
  <!-- Rig physics: faster than the planner's defaults (2, 8): the free joint's Coulomb friction is a
       fixed torque, the arms' reaction torques grow with the acceleration, so fast loops come
       closer to the frictionless prediction (README, "Accuracy"). Memo-ideal: the defaults (slower
       scripts are tracked more closely). -->
  <arg name="max_velocity" default="$(eval 5.0 if mode == 'rig' else 2.0)"
       doc="planner speed limit [rad/s] (driver accepts up to 6); default 5 with mode rig, 2 with memo-ideal"/>
  <arg name="max_acceleration" default="$(eval 60.0 if mode == 'rig' else 8.0)"
       doc="planner acceleration limit [rad/s^2] (driver accepts up to 100); default 60 with mode rig, 8 with memo-ideal"/>
  <arg name="friction_aware" default="$(eval mode == 'rig')"
       doc="true: the planner solves each script against the simulator's free-joint model (/sim/effective_physics); false: the frictionless geometric planner; default true with mode rig"/>
  <arg name="calibration_file" default="none"
       doc="potentiometer calibration file, loaded at start if it exists and written by the calibrate service; none = nominal pot map until calibrate runs, not saved"/>
  <!-- lockstep runs 20-50x faster than real time: 20 Hz of simulated time (1000 messages per wall
       second at 50x) keeps every subscriber (rosbag, robot_state_publisher, the Python nodes) up;
       the 2500 Hz data is in the saved samples (save_data) -->
  <arg name="joint_states_rate" default="$(eval 20.0 if clock == 'lockstep' else 250.0)"
       doc="driver's /joint_states (and lockstep /clock) rate [Hz of loop time]; default 20 in lockstep, 250 in realtime (all 2500 Hz samples are in save_data's bag)"/>
  <arg name="controller_state_rate" default="$(eval 10.0 if clock == 'lockstep' else 50.0)"
       doc="driver's ~controller_state rate [Hz of loop time]; default 10 in lockstep, 50 in realtime"/>
  <arg name="lockstep" value="$(eval clock == 'lockstep')"/>
  <arg name="transport" default="$(eval 'in_process' if clock == 'lockstep' else 'udp')"
       doc="in_process (lockstep only; its default): sim and driver as nodelets of one manager, /rig, on loopback://rig - no datagram or thread switch per cycle | udp: two processes on the UDP pair sim_port/driver_port (realtime's default)"/>
  <arg name="in_process" value="$(eval transport == 'in_process')"/>
  <arg name="gated" default="true"
       doc="lockstep only: the gated clock - simulated time stands still while nothing needs it (planning, the experiment deciding, the recorder subscribing), so a run is a function of its inputs (skater_driver doc/driver.md)"/>
  <arg name="gated_clock" value="$(eval gated and clock == 'lockstep')"/>
  <arg name="diagnostics" default="true" doc="true: diagnostic_aggregator groups the driver's /diagnostics under Rig/Driver on /diagnostics_agg (rosrun skater_bringup rosdiagnostic); on the operator part"/>
  <arg name="part" default="all" doc="all: the whole graph on this host | rig: the host wired to the box, the sim and the driver (the rig manager) | operator: the planner, robot_state_publisher, the ghost, view_helpers and rviz (run the experiment there too); README 'Two machines'"/>
  <arg name="rig_part" value="$(eval part in ('all', 'rig') if part in ('all', 'rig', 'operator') else arg('part:=' + part + ' is not one of all, rig, operator'))"/>
  <arg name="operator_part" value="$(eval part in ('all', 'operator'))"/>

  <param name="use_sim_time" value="$(arg lockstep)"/>
  <param name="robot_description" textfile="$(find skater_description)/urdf/skater.urdf"/>

  <!-- the nodes' own launch files (one definition: the README's by-hand path starts the same ones) -->
  <group if="$(arg rig_part)">
    <node if="$(arg in_process)" pkg="nodelet" type="nodelet" name="rig" args="manager" output="screen" required="true"/>
    <include file="$(find skater_sim)/launch/sim.launch">
      <arg name="load_description" value="false"/>
      <arg name="mode" value="$(arg mode)"/>
      <arg name="clock" value="$(arg clock)"/>
      <arg name="seed" value="$(arg seed)"/>
      <arg name="transport" value="$(eval 'loopback://rig' if in_process else 'udp://127.0.0.1:' + str(sim_port) + '?local=' + str(driver_port))"/>
      <arg name="manager" value="$(eval 'rig' if in_process else 'none')"/>
    </include>
    <include file="$(find skater_driver)/launch/driver.launch">
      <arg name="load_description" value="false"/>
      <arg name="bus" value="$(eval 'loopback://rig' if in_process else 'udp://127.0.0.1:' + str(driver_port) + '?local=' + str(sim_port))"/>
      <arg name="clock" value="$(arg clock)"/>
      <arg name="manager" value="$(eval 'rig' if in_process else 'none')"/>
      <arg name="gated" value="$(arg gated_clock)"/>
      <arg name="calibration_file" value="$(arg calibration_file)"/>
      <arg name="joint_states_rate" value="$(arg joint_states_rate)"/>
      <arg name="controller_state_rate" value="$(arg controller_state_rate)"/>
    </include>
  </group>

  <group if="$(arg operator_part)">
    <include file="$(find skater_planner)/launch/planner.launch">
      <arg name="load_description" value="false"/>
      <arg name="max_velocity" value="$(arg max_velocity)"/>
      <arg name="max_acceleration" value="$(arg max_acceleration)"/>
      <arg name="friction_source" value="$(eval '/sim/effective_physics' if friction_aware else '')"/>
      <arg name="wait_for_execution" value="$(eval not gated_clock)"/>
    </include>
    <param name="planner/method" value="$(arg method)"/>

    <include if="$(arg diagnostics)" file="$(find skater_bringup)/launch/diagnostics.launch"/>
    <include file="$(find skater_bringup)/launch/view.launch">
      <arg name="rviz" value="$(arg rviz)"/>
      <arg name="load_description" value="false"/>
    </include>
  </group>
</launch>
