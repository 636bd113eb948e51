# An open-loop joint script for the two arms, planned by skater_planner (the successor of the
# memo's scripter.c, Walsh & Sastry 1991 sec. 4.1), with the plan's metadata.
# Angles in rad, times in s, the memo's conventions: arm1_joint = psi1, arm2_joint = psi2,
# free_joint = psi3, all counter-clockwise about +z.
# method: sinusoid = memo sec. 3.3 circles u1 = k sin t, u2 = k cos t; max_phase = the loop shape
# of most phase per loop inside the limits; min_effort = Prop. 4 extremal loops; move = shape
# move only (psi3 drifts, predicted_psi3 says how much); loops = a given number of loops;
# correction = residual of a measured run (same loops, planned from the measured psi3).
# (string constants cannot carry comments: the rest of the line is the value)
string METHOD_SINUSOID=sinusoid
string METHOD_MAX_PHASE=max_phase
string METHOD_MIN_EFFORT=min_effort
string METHOD_TIME_OPTIMAL=time_optimal
string METHOD_MOVE=move
string METHOD_LOOPS=loops
string METHOD_CORRECTION=correction

std_msgs/Header header
# joint_names = [arm1_joint, arm2_joint]; every point has positions, velocities, accelerations;
# knots dense enough that linear interpolation reproduces the path to 1e-5 rad.
trajectory_msgs/JointTrajectory trajectory
float64[] predicted_psi3     # predicted free_joint angle at each trajectory point [rad]
float64 start_psi3           # free_joint angle the plan starts from [rad]
float64 target_psi3          # requested final free_joint angle [rad] (NaN if none)
float64 predicted_final_psi3 # [rad]
string method                # one of METHOD_*
uint32 loop_count
float64 loop_amplitude       # loop size parameter (sinusoid: k of u = k (sin t, cos t)) [rad]
float64 phase_per_loop       # geometric phase of one full loop [rad]
float64 effort               # integral of u1^2 + u2^2 over the script [rad^2/s]
float64 duration             # [s]
string model                 # inertia model: pinned | free | override:<file>
skater_msgs/InertiaCoefficients k
