# skater_driver parameters (all optional; these are the defaults, see doc/driver.md for ranges).
bus: "udp://127.0.0.1:20001?local=20000"   # or vcan0 / can0 (SocketCAN)
clock: realtime          # realtime (clock_nanosleep) | lockstep (paced by the box: simulator only)
rate: 2500.0             # [Hz]
rt_priority: 80
lock_memory: true
spin_us: 0.0             # sleep to deadline - spin_us, then busy-wait (needs an isolated core)
gains: {lambda: 20.0, phi: 4.0, k_switch: 40.0, k_pe: 200.0}   # doc/control.md
feed_forward: true
velocity_cutoff_hz: 40.0
free_velocity_cutoff_hz: 30.0
hold: {quiet_band: 0.002, wake_band: 0.004, quiet_velocity: 0.01, stiffness: 25.0, damping: 10.0, filter_hz: 5.0,
       settle_time: 0.1}   # quiet hold (doc/control.md); quiet_band 0: off
motor: {torque_constant: 0.0435, back_emf: 0.0435, resistance: 2.0, amp_gain: 3.0, supply_voltage: 24.0}
encoder_counts_per_rev: 2000
pot: {gain: 0.0014481074481074481, offset: 0.2}   # nominal map (5.93 rad over 4095 counts from 0.2 rad)
safety: {max_missed_frames: 5, max_sequence_errors: 3, tracking_error_max: 0.3, limit_margin: 0.02,
         pot_range_slack: 0.15, heartbeat_timeout: 0.3, max_free_speed: 30.0, pot_jump_counts: 8.0,
         stuck_counts: 16.0, stuck_torque_floor: 0.0, rest_velocity: 0.05}   # trusting the box: doc/driver.md
script: {position_margin: 0.05, max_velocity: 6.0, max_acceleration: 100.0, start_tolerance: 0.05,
         max_duration: 600.0}   # scripts and moves (position_margin >= safety/limit_margin, the fault band)
calibration: {speed: 0.4, torque: 0.12, stall_error: 0.15, stall_motion: 0.01, settle_cycles: 250,
              samples: 250, timeout: 30.0}
joint_states_rate: 250.0
controller_state_rate: 50.0
progress_rate: 10.0
record_seconds: 60.0
script_topic: /planner/script
run_on_receive: true       # run scripts from script_topic at once (not latched ones older than the driver)
lockstep_timeout: 0.5      # [s] lockstep only: wall time to wait for an answer before counting it missing
