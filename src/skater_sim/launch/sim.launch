<launch>
  <!-- The simulated rig and interface box. The driver connects on the other end of
       `transport` (default: the same-host cannelloni UDP pair of skater_can). -->
  <arg name="mode" default="rig"/>            <!-- memo-ideal | rig -->
  <arg name="clock" default="realtime"/>      <!-- realtime | lockstep -->
  <arg name="transport" default="udp://127.0.0.1:20000?local=20001"/>
  <arg name="inertia" default="pinned"/>      <!-- pinned | free -->
  <arg name="seed" default="1"/>
  <arg name="publish_tf" default="false"/>
  <param name="robot_description" textfile="$(find skater_description)/urdf/skater.urdf"/>
  <node pkg="skater_sim" type="sim" name="sim" output="screen" required="true">
    <param name="mode" value="$(arg mode)"/>
    <param name="clock" value="$(arg clock)"/>
    <param name="transport" value="$(arg transport)"/>
    <param name="inertia" value="$(arg inertia)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
  </node>
</launch>
