<launch>
  <!-- The rig's health: diagnostic_aggregator with skater_bringup's analyzers (config/analyzers.yaml)
       groups the driver's /diagnostics under Rig/Driver on /diagnostics_agg. Read it with
       `rosrun skater_bringup rosdiagnostic -l 0 -d`. Started by sim_rig.launch and real_rig.launch
       (diagnostics:=true, on the operator part). -->
  <node pkg="diagnostic_aggregator" type="aggregator_node" name="diagnostic_aggregator">
    <rosparam command="load" file="$(find skater_bringup)/config/analyzers.yaml"/>
  </node>
</launch>
