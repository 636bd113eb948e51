# planner node parameters (limits themselves come from the URDF)
# margin: unset = the driver's script/position_margin (its one home); a larger value may be set
max_velocity: 2.0       # rad/s (at most the URDF velocity limit)
max_acceleration: 8.0   # rad/s^2
knot_tolerance: 1.0e-5  # rad: linear interpolation between knots reproduces the path to this
method: max_phase       # max_phase (most phase per loop) | sinusoid (the memo's circles) | min_effort
settle_time: 0.5        # s after the script before measuring psi3
measure_timeout: 5.0    # s to wait for the arms to report the final shape
arrival_tolerance: 0.02 # rad
feedback_rate: 10.0     # Hz
# friction-aware planning (doc/planner.md): "" = geometric only; else a namespace with a free-joint
# model in skater_sim's key names, e.g. /sim/effective_physics (the simulator's own) or ~friction
friction_source: ""
friction_wait: 30.0        # s to wait for that namespace
friction_step: 2.0e-4      # s, integration step of the body model
friction_tolerance: 5.0e-5 # rad, on the model's final psi3
