// The per-cycle pipeline of the monitor, without any I/O: sensor frame in → command frame out.
// Decodes the box's sensor signals into joint angles (potentiometer calibration, encoder),
// estimates velocities, evaluates the active reference (hold / move / script / calibration),
// runs the sliding-mode law per arm with the rig's feed-forward, converts torque into DAC counts,
// and runs the safety checks (faults latch and zero the motors in this same cycle).
// RT-safe: step() never allocates, locks or logs. Driven by RtLoop (rt_loop.h) and by tests.
#pragma once

#include "skater_driver/calibration.h"
#include "skater_driver/faults.h"
#include "skater_driver/script.h"
#include "skater_driver/sensor_checks.h"
#include "skater_driver/sliding_mode.h"
#include "skater_driver/velocity_estimator.h"

#include <skater_can/codec.h>
#include <skater_can/protocol.h>
#include <skater_description/motor.h>
#include <skater_description/rig_dynamics.h>

#include <array>
#include <cstdint>

namespace skater_driver
{
/// The rig's kinetic energy in q = (psi3, psi1, psi2) and the arm torques (skater_description).
using skater_description::JointLimits;
using skater_description::Mat3;
using skater_description::RigDynamics;
using skater_description::Vec3;
/// DC motor + voltage amplifier, to turn a torque into DAC counts (doc/control.md):
///   V = R tau / Kt + Ke w,  counts = V / (amp_gain * kDacVoltsPerCount). One home: skater_description.
using skater_description::MotorParams;

/// Slow drive to the hard stops (calibrate service).
struct CalibrationParams
{
  double speed = 0.4;          ///< reference speed toward a stop [rad/s]
  double torque = 0.12;        ///< torque limit while seeking a stop [N m]
  double stall_error = 0.15;   ///< reference ahead of the arm by this much = blocked [rad]
  double stall_motion = 0.01;  ///< the arm moved less than this over settle_cycles = at rest [rad]
  int settle_cycles = 250;     ///< at rest this many cycles before sampling
  int samples = 250;           ///< pot readings averaged per stop (<= kMaxCalSamples)
  double timeout = 30.0;       ///< per stop [s]
};
constexpr int kMaxCalSamples = 2500;

/// The quiet hold (doc/control.md, "Quiet hold"). Once an arm has held its reference to within
/// quiet_band (error of the low-passed angle) at under quiet_velocity for settle_cycles, the
/// sliding-mode law is replaced by a soft PD on the low-passed angle and a slow velocity
/// estimate, tau = J (stiffness e_lp - damping v_slow), until |e_lp| exceeds wake_band.
/// Without it the law turns the pots' noise into torque dither far above the free joint's
/// break-away torque (URDF <dynamics friction>): the body creeps while the arms are held
/// (measured figures: doc/control.md). quiet_band = 0: off.
struct HoldParams
{
  double quiet_band = 0.002;      ///< [rad]
  double wake_band = 0.004;       ///< [rad] >= quiet_band
  double quiet_velocity = 0.01;   ///< [rad/s] of the slow estimate
  double stiffness = 25.0;        ///< [1/s^2] (times the joint's inertia -> N m/rad)
  double damping = 10.0;          ///< [1/s] (times the joint's inertia -> N m s/rad)
  double filter_hz = 5.0;         ///< cut-off of the low-passed angle and the slow velocity [Hz]
  int settle_cycles = 250;        ///< cycles inside the band before the law is let go (>= 1)
};

/// Everything the controller needs, validated by DriverConfig (config.h).
struct ControllerParams
{
  std::array<SlidingModeGains, 2> gains;
  bool feed_forward = true;  ///< model-based equivalent control on
  double velocity_cutoff_hz = 40.0;
  double free_velocity_cutoff_hz = 30.0;
  double period = skater_can::kCommandPeriod;  ///< nominal cycle [s]
  MotorParams motor;
  CalibrationParams calibration;
  SafetyConfig safety;
  double pot_range_slack = 0.15;  ///< pot counts may exceed the stops' counts by this [rad]
  int encoder_counts_per_rev = 2000;
  int clear_fault_cycles = 250;   ///< cycles of clear_fault sent on reset / at start-up
  double script_start_tolerance = 0.05;  ///< [rad] script start vs the current reference
  HoldParams hold;
  SensorCheckParams sensor_checks;
};

enum class Mode : uint8_t
{
  kIdle = 0,       ///< motors off
  kHold = 1,       ///< hold the reference position
  kMove = 2,       ///< minimum-jerk move to a target
  kScript = 3,     ///< follow a script (possibly waiting for its start time)
  kCalibrate = 4,  ///< seeking the hard stops
};
const char* modeName(Mode m);

/// Requests from the ROS side (through an SPSC queue; trivially copyable).
struct Request
{
  enum Type : uint8_t
  {
    kNone,
    kMove,        ///< target, duration
    kHold,        ///< hold where the reference (or the arm) is
    kDisable,     ///< motors off (idle)
    kRunScript,   ///< script (owned by the ROS side until kRetired), start_time
    kAbort,       ///< stop a move/script/calibration, hold the current reference
    kEstop,
    kReset,
    kCalibrate,
    kApplyCalibration,  ///< maps
  };
  Type type = kNone;
  uint32_t id = 0;
  std::array<double, 2> target{ { 0.0, 0.0 } };  ///< [rad]
  double duration = 0.0;                         ///< [s]
  double start_time = 0.0;                       ///< loop time [s]
  const ScriptInterpolator* script = nullptr;
  std::array<PotMap, 2> maps{};
};

/// Replies and notices from the loop (through an SPSC queue).
struct Event
{
  enum Type : uint8_t
  {
    kNone,
    kAccepted,      ///< request id accepted
    kRejected,      ///< request id rejected: code says why
    kScriptDone,    ///< script finished (value = id of the run request)
    kRetired,       ///< the loop no longer uses `script`: the ROS side may free it
    kCalibrationData,  ///< the stops were sampled: call CalibrationData on the controller
    kFault,         ///< a fault latched: bits in `faults`
  };
  enum Code : uint8_t
  {
    kOk,
    kFaultLatched,      ///< refused: a fault is latched (faults)
    kCausepresent,      ///< reset refused: cause still present (faults)
    kStartMismatch,     ///< script start far from the current reference
    kBusy,              ///< calibrating
    kBadTarget,         ///< move target outside limits - margin
    kNotCalibrated,
    kCalibrationFailed, ///< a stop was not found within the timeout
    kScriptRunning,     ///< refused: a script is running (abort or disable it first)
  };
  Type type = kNone;
  Code code = kOk;
  uint32_t id = 0;
  uint32_t faults = 0;
  const ScriptInterpolator* script = nullptr;
};

/// The inputs of one cycle.
struct CycleInput
{
  double time = 0.0;   ///< loop time [s] (monotonic or lockstep cycle count x period)
  double dt = skater_can::kCommandPeriod;  ///< time since the previous cycle [s]
  bool have_sensor = false;  ///< a fresh Sensor (the answer to the last command) arrived
  skater_can::SensorFrame sensor;
  bool stale_sensor = false; ///< only an answer to an earlier command arrived (not used)
  int64_t encoder_count = 0; ///< the link's continuous (re-homed) encoder count of `sensor`
  bool bus_off = false;
  bool box_fault = false;   ///< the fresh Sensor reports a latched fault or an e-stop
  /// fault:: bits the link holds against the box this cycle (heartbeat, version, box reset,
  /// foreign Command, encoder jump); RtLoop maps them from skater_can::link_fault.
  uint32_t link_faults = 0;
};

/// One cycle's full record (for topics, the data log, the save-data service).
struct CycleRecord
{
  uint64_t cycle = 0;
  double time = 0.0;
  Mode mode = Mode::kIdle;
  uint32_t faults = 0;  ///< latched
  uint32_t causes = 0;  ///< fault causes present this cycle (a reset needs 0)
  bool have_sensor = false;
  uint8_t seq_sent = 0;
  uint8_t seq_echo = 0;
  std::array<uint16_t, 2> pot{ { 0, 0 } };
  int64_t encoder = 0;          ///< continuous count
  std::array<double, 2> q{ { 0, 0 } }, qd{ { 0, 0 } };
  std::array<double, 2> q_d{ { 0, 0 } }, qd_d{ { 0, 0 } }, qdd_d{ { 0, 0 } };
  std::array<double, 2> e{ { 0, 0 } }, s{ { 0, 0 } }, tau_eq{ { 0, 0 } }, tau{ { 0, 0 } };
  std::array<int16_t, 2> dac{ { 0, 0 } };
  std::array<bool, 2> quiet{ { false, false } };  ///< quiet hold: tau is its soft PD, tau_eq 0
  double psi3 = 0.0, psi3_dot = 0.0;
  double script_time = -1.0;  ///< time into the running script [s], -1 if none
  uint32_t wake_latency_ns = 0;
  uint32_t compute_ns = 0;
};

/// Readings collected at the stops by the calibration routine (read after kCalibrationData).
struct CalibrationData
{
  std::array<std::array<int, 2>, 2> n{};  ///< [arm][stop lower/upper]
  std::array<std::array<std::array<double, kMaxCalSamples>, 2>, 2> counts{};
};

class Controller
{
public:
  /// @param rig the rig from the URDF (skater_description::loadRig); its dynamics take the
  /// rotor inertia of p.motor. @param cal the potentiometer maps to start with.
  Controller(const skater_description::Rig& rig, const ControllerParams& p, const PotCalibration& cal);
  /// The rig's dynamics the feed-forward uses (limits included).
  const RigDynamics& dynamics() const { return dyn_; }

  /// Hand in a request (RT thread, before step()). Replies go to `events` via pushEvent.
  void handle(const Request& r);
  /// One cycle: fills `cmd` (the frame to send) and `rec`. The motors are zeroed (enable
  /// false, set-points 0) in the same cycle a fault latches.
  void step(const CycleInput& in, skater_can::CommandFrame& cmd, CycleRecord& rec);

  /// Pops the next event (RT thread side buffer, drained by RtLoop into its queue).
  bool popEvent(Event& e);

  Mode mode() const { return mode_; }
  /// Work that needs the clock to run: a move, a script (also waiting for its start), a
  /// calibration, the start-up/reset fault clearing, an e-stop to latch. Idle and hold need
  /// none (the gated lockstep clock stands still then, rt_loop.h).
  bool busy() const
  {
    return mode_ == Mode::kMove || mode_ == Mode::kScript || mode_ == Mode::kCalibrate || clear_fault_left_ > 0 ||
           reset_pending_ || estop_request_;
  }
  /// Arm j is in the quiet hold (soft PD on filtered signals instead of the law).
  bool quiet(int j) const { return quiet_[j]; }
  uint32_t faults() const { return safety_.latched(); }
  const SafetyMonitor& safety() const { return safety_; }
  const CalibrationData& calibrationData() const { return cal_data_; }
  const std::array<PotMap, 2>& potMaps() const { return maps_; }
  bool calibrated() const { return calibrated_; }
  /// Torque [N m] -> DAC counts at joint speed w [rad/s] (clamped to the DAC range).
  int16_t torqueToDac(double tau, double w) const;

private:
  void pushEvent(const Event& e);
  /// Hands the active script (if any) back to the non-RT side (Event::kRetired); no script after.
  void retireScript();
  void applyMaps(const std::array<PotMap, 2>& maps);
  /// The arms' angles from pot_ on the current maps, the estimators restarted there at rest.
  void restartEstimators();
  void enterHold();
  void allowFrom(const std::array<double, 2>& q);
  void reference(double t, Reference& r);
  void calibrationStep(double t, Reference& r, std::array<double, 2>& tau_max);

  RigDynamics dyn_;
  ControllerParams p_;
  SafetyMonitor safety_;
  std::array<PotMap, 2> maps_;
  bool calibrated_ = false;
  std::array<VelocityEstimator, 2> vel_;
  std::array<VelocityEstimator, 2> vel_slow_;  ///< quiet hold
  VelocityEstimator vel_free_;
  Mode mode_ = Mode::kIdle;
  uint64_t cycle_ = 0;
  bool estop_request_ = false;
  int clear_fault_left_ = 0;
  uint32_t reset_id_ = 0;
  bool reset_pending_ = false;
  uint32_t last_faults_ = 0;
  bool have_state_ = false;
  std::array<double, 2> q_{ { 0, 0 } }, qd_{ { 0, 0 } };
  std::array<double, 2> q_lp_{ { 0, 0 } };    ///< low-passed angles (quiet hold)
  double lp_dt_ = -1.0, lp_a_ = 0.0;          ///< the low-pass's interval and coefficient
  std::array<double, 2> qd_slow_{ { 0, 0 } };  ///< slow velocity estimate (quiet hold)
  std::array<double, 2> joint_inertia_{ { 0, 0 } };  ///< this cycle's reduced inertia
  std::array<bool, 2> quiet_{ { false, false } };
  std::array<int, 2> quiet_count_{ { 0, 0 } };
  double psi3_ = 0.0, psi3_dot_ = 0.0;
  int64_t enc_count_ = 0;
  SensorChecks checks_;
  std::array<double, 2> applied_tau_{ { 0, 0 } };  ///< torque sent last cycle (0 when disabled)
  std::array<double, 2> still_tau_{ { 0, 0 } };    ///< torque that would have kept arm j still
  uint32_t sensor_causes_ = 0;                     ///< this cycle's sensor-check fault bits
  double sensor_dt_ = 0.0;
  bool startup_ = true;
  std::array<uint16_t, 2> pot_{ { 0, 0 } };
  // hold / move
  std::array<double, 2> hold_{ { 0, 0 } };
  std::array<double, 2> allow_lo_{ { 1e300, 1e300 } }, allow_hi_{ { -1e300, -1e300 } };
  std::array<double, 2> move_from_{ { 0, 0 } }, move_to_{ { 0, 0 } };
  double move_t0_ = 0.0, move_T_ = 1.0;
  // script
  const ScriptInterpolator* script_ = nullptr;
  uint32_t script_id_ = 0;
  double script_t0_ = 0.0;
  bool script_started_ = false;
  Reference last_ref_;
  double last_ref_time_ = 0.0;
  // calibration
  int cal_arm_ = 0, cal_stop_ = 0;  // arm 0/1, stop 0 lower / 1 upper / 2 back to centre
  double cal_ref_ = 0.0, cal_t0_ = 0.0;
  int cal_rest_ = 0;
  double cal_anchor_ = 0.0;
  uint32_t cal_id_ = 0;
  CalibrationData cal_data_;
  // outgoing events (fixed ring, drained every cycle by the loop)
  std::array<Event, 32> ev_{};
  std::size_t ev_head_ = 0, ev_tail_ = 0;
};

}  // namespace skater_driver
