# Progress of the script skater_driver is running (published at ~progress_rate).
uint8 STATE_NONE=0       # no script loaded
uint8 STATE_LOADED=1     # validated, not running
uint8 STATE_WAITING=2    # run requested, waiting for its start time
uint8 STATE_RUNNING=3
uint8 STATE_DONE=4
uint8 STATE_ABORTED=5    # aborted or stopped by a fault
std_msgs/Header header
uint8 state
uint32 script_id
float64 elapsed          # [s] into the script
float64 duration         # [s]
float64 fraction         # elapsed / duration, in [0, 1]
float64[2] rms_error     # RMS tracking error of (arm1_joint, arm2_joint) so far [rad]
float64[2] max_error     # [rad]
float64 psi3_start       # free joint at the start [rad]
float64 psi3             # free joint now [rad]
string message
