<launch>
  <!-- The rig's model on tf: robot_state_publisher from /joint_states.
       use_jsp:=true adds joint_state_publisher (a fixed pose, or the GUI with gui:=true);
       rviz:=true opens rviz with the package's config. Headless by default. -->
  <arg name="model" default="$(find skater_description)/urdf/skater.urdf"/>
  <arg name="use_jsp" default="true"/>
  <arg name="gui" default="false"/>
  <arg name="rviz" default="false"/>
  <!-- robot_state_publisher drops joint states arriving faster than this rate -->
  <arg name="publish_frequency" default="250.0"/>
  <arg name="rviz_config" default="$(find skater_description)/rviz/skater.rviz"/>

  <param name="robot_description" textfile="$(arg model)"/>

  <group if="$(arg use_jsp)">
    <node name="joint_state_publisher" pkg="joint_state_publisher" type="joint_state_publisher"
          unless="$(arg gui)">
      <rosparam param="zeros">{arm1_joint: 2.0, arm2_joint: 4.2, free_joint: 0.0}</rosparam>
    </node>
    <node name="joint_state_publisher_gui" pkg="joint_state_publisher_gui"
          type="joint_state_publisher_gui" if="$(arg gui)"/>
  </group>

  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
    <param name="publish_frequency" value="$(arg publish_frequency)"/>
  </node>

  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(arg rviz_config)"/>
</launch>
