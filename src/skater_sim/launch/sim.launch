<launch>
  <!-- The simulated rig and interface box. The driver connects on the other end of
       `transport` (default: the same-host cannelloni UDP pair of skater_can). -->
  <arg name="mode" default="rig" doc="simulated physics: rig | memo-ideal (doc/sim.md)"/>
  <arg name="clock" default="realtime" doc="realtime | lockstep (one 400 us box cycle per command frame)"/>
  <arg name="transport" default="udp://127.0.0.1:20000?local=20001" doc="CAN link to the driver: a SocketCAN interface (vcan0) or the UDP pair udp://HOST:PORT?local=PORT"/>
  <arg name="inertia" default="pinned" doc="inertia model: pinned (the rig as built) | free (free-floating)"/>
  <arg name="seed" default="1" doc="random seed of the simulator"/>
  <arg name="publish_tf" default="false" doc="true: the simulator publishes its true pose on tf"/>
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
