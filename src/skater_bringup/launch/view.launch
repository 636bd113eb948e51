<launch>
  <!-- What every view of the rig needs (live or replayed): robot_state_publisher from /joint_states
       (world -> middle_body from the free-joint encoder, arms from the pots; fixed joints latched on
       /tf_static), the desired-pose ghost (a second robot_state_publisher, tf_prefix "desired", fed
       by view_helpers from the controller's desired angles and the planner's predicted psi3),
       the heading trail marker (view_helpers also puts world -> desired/world on /tf_static:
       Debian's tf2_ros has no static_transform_publisher binary), and rviz with this package's config when rviz:=true. -->
  <arg name="rviz" default="false" doc="true: open rviz with rviz_config (needs a display)"/>
  <arg name="rviz_config" default="$(find skater_bringup)/rviz/skater_bringup.rviz" doc="rviz config file"/>
  <arg name="script_topic" default="/planner/script" doc="skater_msgs/JointScript topic view_helpers draws the ghost and predicted heading from"/>
  <arg name="load_description" default="true" doc="true: set robot_description from skater_description's URDF (false: already set)"/>
  <!-- set here too: robot_state_publisher reads it once at start, and in the README's by-hand path
       this file may start before the sim, driver or planner launch files have set it -->
  <param if="$(arg load_description)" name="robot_description" textfile="$(find skater_description)/urdf/skater.urdf"/>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
    <!-- rsp drops joint states arriving faster than this; /joint_states comes at 250 Hz -->
    <param name="publish_frequency" value="1000.0"/>
  </node>
  <group ns="desired">
    <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
      <param name="tf_prefix" value="desired"/>
      <param name="publish_frequency" value="1000.0"/>
    </node>
  </group>
  <node name="view_helpers" pkg="skater_bringup" type="view_helpers">
    <param name="script_topic" value="$(arg script_topic)"/>
  </node>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(arg rviz_config)"/>
</launch>
