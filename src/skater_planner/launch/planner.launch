<launch>
  <!-- The planner node, /planner, with the shipped config/planner.yaml; robot_description from the
       rig's URDF unless already set. The arguments below override planner.yaml only when given
       ("config" = planner.yaml's value). One definition: skater_bringup's sim_rig.launch and
       real_rig.launch include this file, and the README's by-hand path starts it on its own.
       Arguments: roslaunch -\-ros-args skater_planner planner.launch -->
  <arg name="model" default="pinned" doc="inertia model of the planner: pinned (the rig as built) | free (free-floating)"/>
  <arg name="load_description" default="true" doc="true: set robot_description from skater_description's URDF (false: already set)"/>
  <arg name="max_velocity" default="config" doc="speed limit of the scripts [rad/s] (at most the URDF's; the driver accepts up to 6); config = planner.yaml's"/>
  <arg name="max_acceleration" default="config" doc="acceleration limit of the scripts [rad/s^2] (the driver accepts up to 100); config = planner.yaml's"/>
  <arg name="friction_source" default="config"
       doc="friction-aware planning: namespace of a free-joint model in skater_sim's key names (/sim/effective_physics: the simulator's own; ~friction: identified values); config = planner.yaml's (frictionless)"/>
  <arg name="wait_for_execution" default="true"
       doc="true: the reorient action follows the script on /joint_states until the arms arrive | false: it reports once the script is published (needed on the driver's gated clock, which stands still until the experiment advances it)"/>
  <param if="$(arg load_description)" name="robot_description" textfile="$(find skater_description)/urdf/skater.urdf"/>
  <node pkg="skater_planner" type="planner" name="planner" output="screen">
    <param name="model" value="$(arg model)"/>
    <rosparam command="load" file="$(find skater_planner)/config/planner.yaml"/>
    <param unless="$(eval max_velocity == 'config')" name="max_velocity" type="double" value="$(arg max_velocity)"/>
    <param unless="$(eval max_acceleration == 'config')" name="max_acceleration" type="double" value="$(arg max_acceleration)"/>
    <param unless="$(eval friction_source == 'config')" name="friction_source" type="str" value="$(arg friction_source)"/>
    <param name="wait_for_execution" value="$(arg wait_for_execution)"/>
  </node>
</launch>
