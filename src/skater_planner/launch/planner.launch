<launch>
  <!-- The planner node; robot_description from the rig's URDF unless already set. -->
  <arg name="model" default="pinned" doc="inertia model of the planner: pinned (the rig as built) | free (free-floating)"/>
  <arg name="load_description" default="true" doc="true: set robot_description from skater_description's URDF (false: already set)"/>
  <param if="$(arg load_description)" name="robot_description" textfile="$(find skater_description)/urdf/skater.urdf"/>
  <node pkg="skater_planner" type="planner" name="planner" output="screen">
    <param name="model" value="$(arg model)"/>
    <rosparam command="load" file="$(find skater_planner)/config/planner.yaml"/>
  </node>
</launch>
