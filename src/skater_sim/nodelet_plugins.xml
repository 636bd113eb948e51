<library path="lib/libskater_sim_nodelet">
  <class name="skater_sim/Sim" type="skater_sim::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>The simulated rig and its interface box (the node skater_sim/sim as a nodelet). In
      lockstep with ~transport loopback://NAME it shares the driver's nodelet manager and steps one
      cycle inside each of the driver's Command sends (doc/sim.md).</description>
  </class>
</library>
