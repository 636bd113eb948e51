<launch>
  <!-- The planner node; robot_description from the rig's URDF unless already set. -->
  <arg name="model" default="pinned"/>
  <arg name="load_description" default="true"/>
  <param if="$(arg load_description)" name="robot_description" textfile="$(find skater_description)/urdf/skater.urdf"/>
  <node pkg="skater_planner" type="planner" name="planner" output="screen">
    <param name="model" value="$(arg model)"/>
    <rosparam command="load" file="$(find skater_planner)/config/planner.yaml"/>
  </node>
</launch>
