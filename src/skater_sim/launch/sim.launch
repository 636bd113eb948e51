<launch>
  <!-- The simulated rig and interface box, node /sim. The driver connects on the other end of
       `transport` (default: the same-host cannelloni UDP pair of skater_can). One definition:
       skater_bringup's sim_rig.launch includes this file (manager:=rig there in lockstep), and the
       README's by-hand path starts it on its own.
       Arguments: roslaunch -\-ros-args skater_sim sim.launch -->
  <arg name="mode" default="rig" doc="simulated physics: rig | memo-ideal (doc/sim.md)"/>
  <arg name="clock" default="realtime" doc="realtime | lockstep (one 400 us box cycle per command frame)"/>
  <arg name="transport" default="udp://127.0.0.1:20000?local=20001" doc="CAN link to the driver: a SocketCAN interface (vcan0), the UDP pair udp://HOST:PORT?local=PORT, or loopback://NAME (in one process with the driver: manager)"/>
  <arg name="inertia" default="pinned" doc="inertia model: pinned (the rig as built) | free (free-floating)"/>
  <arg name="seed" default="1" doc="random seed of the simulator"/>
  <arg name="publish_tf" default="false" doc="true: the simulator publishes its true pose on tf"/>
  <arg name="manager" default="none"
       doc="none: the sim in its own process (node skater_sim/sim) | NAME: the nodelet skater_sim/Sim loaded into the running nodelet manager NAME (with the driver on loopback://...)"/>
  <arg name="load_description" default="true" doc="true: set robot_description from skater_description's URDF (false: already set)"/>
  <param if="$(arg load_description)" name="robot_description" textfile="$(find skater_description)/urdf/skater.urdf"/>
  <group ns="sim">
    <param name="mode" value="$(arg mode)"/>
    <param name="clock" value="$(arg clock)"/>
    <param name="transport" value="$(arg transport)"/>
    <param name="inertia" value="$(arg inertia)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
  </group>
  <node if="$(eval manager == 'none')" pkg="skater_sim" type="sim" name="sim" output="screen" required="true"/>
  <node unless="$(eval manager == 'none')" pkg="nodelet" type="nodelet" name="sim" args="load skater_sim/Sim $(arg manager)"
        output="screen" required="true"/>
</launch>
