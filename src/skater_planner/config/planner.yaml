# planner node parameters (limits themselves come from the URDF)
margin: 0.05            # rad kept from the joint limits by every sample
max_velocity: 2.0       # rad/s (at most the URDF velocity limit)
max_acceleration: 8.0   # rad/s^2
knot_tolerance: 1.0e-5  # rad: linear interpolation between knots reproduces the path to this
method: sinusoid        # sinusoid | max_phase | min_effort
settle_time: 0.5        # s after the script before measuring psi3
measure_timeout: 5.0    # s to wait for the arms to report the final shape
arrival_tolerance: 0.02 # rad
feedback_rate: 10.0     # Hz
