# diagnostic_aggregator analyzers for the skater stack (sim_rig.launch / real_rig.launch start
# the aggregator with diagnostics:=true, the default). The driver publishes four statuses on
# /diagnostics ("skater_driver: loop | can | safety | calibration", doc/driver.md); they are
# grouped under "Rig/Driver" on /diagnostics_agg, and a missing one is reported stale.
# Read them with: rosrun skater_bringup rosdiagnostic [-l 0] [-d]
pub_rate: 1.0
analyzers:
  rig:
    type: diagnostic_aggregator/AnalyzerGroup
    path: Rig
    analyzers:
      driver:
        type: diagnostic_aggregator/GenericAnalyzer
        path: Driver
        find_and_remove_prefix: ['skater_driver: ']
        expected: ['skater_driver: loop', 'skater_driver: can', 'skater_driver: safety',
                   'skater_driver: calibration']
        timeout: 5.0
