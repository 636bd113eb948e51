<launch>
  <!-- The rig's model on tf: robot_state_publisher from /joint_states.
       use_jsp:=true adds joint_state_publisher (a fixed pose, or the GUI with gui:=true);
       rviz:=true opens rviz with the package's config. Headless by default. -->
  <arg name="model" default="$(find skater_description)/urdf/skater.urdf" doc="URDF loaded as robot_description"/>
  <arg name="use_jsp" default="true" doc="true: joint_state_publisher publishes a fixed pose (false: /joint_states comes from elsewhere)"/>
  <arg name="gui" default="false" doc="true: joint_state_publisher_gui (sliders) instead of the fixed pose"/>
  <arg name="rviz" default="false" doc="true: open rviz with rviz_config (needs a display)"/>
  <arg name="publish_frequency" default="250.0"
       doc="robot_state_publisher's rate [Hz]; it drops joint states arriving faster than this"/>
  <arg name="rviz_config" default="$(find skater_description)/rviz/skater.rviz" doc="rviz config file"/>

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
