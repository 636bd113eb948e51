<launch>
  <!-- The real rig: skater_driver on SocketCAN (can0 by default) in real time + the planner +
       robot_state_publisher and the view helpers; rviz optional. Bring the interface up first
       (README "Real hardware"):  sudo ip link set can0 type can bitrate 1000000 restart-ms 100
                                  sudo ip link set can0 up txqueuelen 1000
       The box speaks skater_can's protocol (src/skater_can/doc/protocol.md) at 1 Mbit/s.
       part:=rig / part:=operator split it over two hosts (README "Two machines").
       Arguments: roslaunch -\-ros-args skater_bringup real_rig.launch -->
  <arg name="bus" default="can0" doc="CAN interface of the interface box (SocketCAN name, e.g. can0)"/>
  <arg name="rviz" default="false" doc="true: open rviz with skater_bringup's config (needs a display)"/>
  <arg name="method" default="max_phase" doc="planner method: max_phase (the most phase per loop) | sinusoid (the memo's circles) | min_effort"/>
  <arg name="max_velocity" default="2.0"
       doc="planner speed limit [rad/s] (the driver accepts scripts up to 6 rad/s)"/>
  <arg name="max_acceleration" default="8.0"
       doc="planner acceleration limit [rad/s^2] (the driver accepts scripts up to 100 rad/s^2)"/>
  <arg name="calibration_file" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/skater_calibration.yaml')"
       doc="potentiometer calibration: loaded at start if it exists, written by the calibrate service (default under ROS_HOME, else ~/.ros); none = nominal pot map, calibrate does not save"/>
  <arg name="friction_file" default="none"
       doc="friction-aware planning: a free-joint model YAML in skater_sim's key names (e.g. what identify_friction wrote from an earlier run, README 'Real hardware'); none = the frictionless geometric planner"/>
  <arg name="diagnostics" default="true" doc="true: diagnostic_aggregator groups the driver's /diagnostics under Rig/Driver on /diagnostics_agg (rosrun skater_bringup rosdiagnostic); on the operator part"/>
  <arg name="part" default="all" doc="all: the whole graph on this host | rig: the host wired to the box, the driver on the box's CAN | operator: the planner, robot_state_publisher, the ghost, view_helpers and rviz (run the experiment there too); README 'Two machines'"/>
  <arg name="rig_part" value="$(eval part in ('all', 'rig') if part in ('all', 'rig', 'operator') else arg('part:=' + part + ' is not one of all, rig, operator'))"/>
  <arg name="operator_part" value="$(eval part in ('all', 'operator'))"/>
  <param name="use_sim_time" value="false"/>
  <param name="robot_description" textfile="$(find skater_description)/urdf/skater.urdf"/>
  <include if="$(arg rig_part)" file="$(find skater_driver)/launch/driver.launch">
    <arg name="load_description" value="false"/>
    <arg name="bus" value="$(arg bus)"/>
    <arg name="clock" value="realtime"/>
    <arg name="calibration_file" value="$(arg calibration_file)"/>
  </include>
  <group if="$(arg operator_part)">
    <include file="$(find skater_planner)/launch/planner.launch">
      <arg name="load_description" value="false"/>
      <arg name="max_velocity" value="$(arg max_velocity)"/>
      <arg name="max_acceleration" value="$(arg max_acceleration)"/>
    </include>
    <param name="planner/method" value="$(arg method)"/>
    <group if="$(eval friction_file not in ('', 'none'))">
      <rosparam command="load" file="$(arg friction_file)" ns="planner/friction"/>
      <param name="planner/friction_source" value="~friction"/>
    </group>
    <include if="$(arg diagnostics)" file="$(find skater_bringup)/launch/diagnostics.launch"/>
    <include file="$(find skater_bringup)/launch/view.launch">
      <arg name="rviz" value="$(arg rviz)"/>
      <arg name="load_description" value="false"/>
    </include>
  </group>
</launch>
