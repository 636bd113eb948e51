# One 400 us cycle of skater_driver's joint loops (also the per-sample record of its save-data
# bags). Arrays are (arm1_joint, arm2_joint). Angles [rad], velocities [rad/s], torques [N m].
# Sliding-mode law (skater_driver doc/control.md): e = q_desired - q, s = de + lambda e.
uint8 MODE_IDLE=0
uint8 MODE_HOLD=1
uint8 MODE_MOVE=2
uint8 MODE_SCRIPT=3
uint8 MODE_CALIBRATE=4
std_msgs/Header header
uint64 cycle                # loop cycle number (contiguous when nothing was dropped)
float64 loop_time           # [s] loop clock (monotonic since start, or cycles x period in lockstep)
uint8 mode
uint32 faults               # latched fault bits (skater_driver faults.h), 0 = none
bool have_sensor            # a sensor frame answered the previous command
uint8 seq_sent              # command frame sequence number
uint8 seq_echo              # sensor frame's echo
float64[2] q_desired
float64[2] qd_desired
float64[2] qdd_desired      # [rad/s^2]
float64[2] q                # measured (potentiometers through the calibration)
float64[2] qd               # filtered differentiator
float64[2] error
float64[2] s                # sliding variable [rad/s]
float64[2] tau_eq           # model-based equivalent control
float64[2] tau              # total command after saturation (0 when the motors are off)
int16[2] dac                # command frame set-points [DAC counts]
bool[2] quiet               # quiet hold (doc/control.md 3a): tau is a soft PD on the low-passed
                            # angle, tau_eq 0, and dac uses the slow velocity for back-EMF
uint16[2] pot               # raw potentiometer ADC counts
int64 encoder               # free-joint encoder, unwrapped [counts]
float64 psi3                # free joint angle from the encoder [rad]
float64 psi3_dot            # [rad/s]
float64 script_time         # time into the running script [s], -1 if none
uint32 wake_latency_ns      # cycle start - deadline (real-time mode)
uint32 compute_ns           # cycle compute time
