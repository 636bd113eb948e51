# Ground truth of the simulated rig (skater_sim), published at a decimated rate. The driver
# publishes the measured state; this is what really happened. Angles: memo Prop. 2.
std_msgs/Header header
float64 sim_time          # simulated time [s]
uint64 cycle              # 400 us cycles simulated
float64 psi3              # free joint = middle body heading, unwrapped (total winding) [rad]
float64 psi1              # arm1_joint [rad]
float64 psi2              # arm2_joint [rad]
float64 psi3_dot          # [rad/s]
float64 psi1_dot          # [rad/s]
float64 psi2_dot          # [rad/s]
float64 angular_momentum  # about the pivot [N m s]
float64 energy            # kinetic + potential [J]
bool motors_enabled
float64[2] motor_torque   # arm1, arm2 [N m]
bool free_joint_stuck     # in stiction
uint16 fault_flags        # skater_can fault:: bits latched in the box
uint8 box_state           # skater_can BoxState: 0 init, 1 disabled, 2 enabled, 3 fault
