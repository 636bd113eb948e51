<library path="lib/libskater_driver_nodelet">
  <class name="skater_driver/Driver" type="skater_driver::DriverNodelet" base_class_type="nodelet::Nodelet">
    <description>The skater driver (the node skater_driver/driver as a nodelet). With ~bus
      loopback://NAME in lockstep it shares a nodelet manager with skater_sim/Sim and the box
      steps inside each Command send (doc/driver.md).</description>
  </class>
</library>
