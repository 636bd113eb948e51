<launch>
  <!-- The simulated rig (skater_sim) and the driver on the fallback UDP transport. -->
  <arg name="clock" default="realtime" doc="realtime | lockstep (one box cycle per command frame)"/>
  <arg name="mode" default="rig" doc="simulated physics: rig | memo-ideal (skater_sim doc/sim.md)"/>
  <arg name="seed" default="1" doc="random seed of the simulator"/>
  <include file="$(find skater_sim)/launch/sim.launch">
    <arg name="clock" value="$(arg clock)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="transport" value="udp://127.0.0.1:20000?local=20001"/>
  </include>
  <include file="$(find skater_driver)/launch/driver.launch">
    <arg name="clock" value="$(arg clock)"/>
    <arg name="bus" value="udp://127.0.0.1:20001?local=20000"/>
    <arg name="load_description" value="false"/>
    <!-- lockstep here runs flat out on the wall clock's stamps (no /clock, no gated clock: the
         monitor's moves run without anyone advancing time; skater_bringup's sim_rig.launch is
         the gated, use_sim_time graph) -->
    <arg name="gated" value="false"/>
    <arg name="publish_clock" value="false"/>
  </include>
</launch>
