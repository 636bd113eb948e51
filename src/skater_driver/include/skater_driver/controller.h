// The per-cycle pipeline of the monitor, without any I/O: sensor frame in -> command frame out.
// step() is a short pipeline of parts, each in its own file:
//   estimate   StateEstimator (estimator.h): pot maps, encoder, velocities, pot plausibility
//   reference  hold | MoveReference (move.h) | ScriptFollower (script_follower.h) |
//              CalibrationMotion (calibration_motion.h), and the mode they leave behind
//   law        rigFeedForward (feed_forward.h) + slidingModeLaw (sliding_mode.h), then the
//              QuietHold (quiet_hold.h) for a settled arm
//   safety     SafetyMonitor + LimitAllowance (faults.h), ResetHandshake (reset_handshake.h):
//              a fault latches and zeroes the motors in this same cycle
//   frame      MotorOutput (motor_output.h): torque -> DAC counts, enable/e-stop/clear_fault
//   record     the CycleRecord
// handle() takes the requests of the non-real-time side (one function per request type).
// RT-safe: step() and handle() never allocate, lock or log (every part's storage is a member).
// Driven by RtLoop (rt_loop.h) and by tests.
#pragma once

#include "skater_driver/calibration.h"
#include "skater_driver/calibration_motion.h"
#include "skater_driver/estimator.h"
#include "skater_driver/faults.h"
#include "skater_driver/motor_output.h"
#include "skater_driver/move.h"
#include "skater_driver/quiet_hold.h"
#include "skater_driver/reset_handshake.h"
#include "skater_driver/script.h"
#include "skater_driver/script_follower.h"
#include "skater_driver/script_validator.h"
#include "skater_driver/sensor_checks.h"
#include "skater_driver/sliding_mode.h"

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
  int clear_fault_cycles = 250;  ///< cycles of clear_fault sent on reset / at start-up
  /// The moves' and the scripts' limits (script/*: position_margin, max_velocity,
  /// max_acceleration, start_tolerance); the joint limits are the rig's (set at construction).
  ScriptLimits script;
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
    kMove,       ///< target, duration
    kHold,       ///< hold where the reference (or the arm) is
    kDisable,    ///< motors off (idle)
    kRunScript,  ///< script (borrowed from the non-RT side's ScriptStore until kRetired), start_time
    kAbort,      ///< stop a move/script/calibration, hold the current reference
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
    kAccepted,         ///< request id accepted
    kRejected,         ///< request id rejected: code says why
    kScriptDone,       ///< script finished (value = id of the run request)
    kRetired,          ///< the loop no longer uses `script` (exactly one per kRunScript handled; id = its id)
    kCalibrationData,  ///< the stops were sampled: call CalibrationData on the controller
    kFault,            ///< a fault latched: bits in `faults`
  };
  enum Code : uint8_t
  {
    kOk,
    kFaultLatched,   ///< refused: a fault is latched (faults)
    kCausepresent,   ///< reset refused: cause still present (faults)
    kStartMismatch,  ///< script start far from the current reference
    kBusy,           ///< calibrating
    kBadTarget,      ///< move target outside limits - margin
    kNotCalibrated,
    kCalibrationFailed,  ///< a stop was not found within the timeout
    kScriptRunning,      ///< refused: a script is running (abort or disable it first)
    kMoveTooFast,        ///< move: peak velocity/acceleration over script/max_* (checkMove)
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
  double time = 0.0;                       ///< loop time [s] (monotonic or lockstep cycle count x period)
  double dt = skater_can::kCommandPeriod;  ///< time since the previous cycle [s]
  bool have_sensor = false;                ///< a fresh Sensor (the answer to the last command) arrived
  skater_can::SensorFrame sensor;
  bool stale_sensor = false;  ///< only an answer to an earlier command arrived (not used)
  int64_t encoder_count = 0;  ///< the link's continuous (re-homed) encoder count of `sensor`
  bool bus_off = false;
  bool box_fault = false;  ///< the fresh Sensor reports a latched fault or an e-stop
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
  int64_t encoder = 0;  ///< continuous count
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

class Controller
{
public:
  /// @param rig the rig from the URDF (skater_description::loadRig); its dynamics take the
  /// rotor inertia of p.motor. @param cal the potentiometer maps to start with.
  Controller(const skater_description::Rig& rig, const ControllerParams& p, const PotCalibration& cal);
  /// The rig's dynamics the feed-forward uses (limits included).
  const RigDynamics& dynamics() const
  {
    return dyn_;
  }

  /// Hand in a request (RT thread, before step()). Replies go to the events (popEvent).
  void handle(const Request& r);
  /// One cycle: fills `cmd` (the frame to send) and `rec`. The motors are zeroed (enable
  /// false, set-points 0) in the same cycle a fault latches.
  void step(const CycleInput& in, skater_can::CommandFrame& cmd, CycleRecord& rec);

  /// Pops the next event (RT thread side buffer, drained by RtLoop into its queue).
  bool popEvent(Event& e);

  Mode mode() const
  {
    return mode_;
  }
  /// Work that needs the clock to run: a move, a script (also waiting for its start), a
  /// calibration, the start-up/reset fault clearing, an e-stop to latch. Idle and hold need
  /// none (the gated lockstep clock stands still then, rt_loop.h).
  bool busy() const
  {
    return mode_ == Mode::kMove || mode_ == Mode::kScript || mode_ == Mode::kCalibrate || reset_.clearing() ||
           reset_.pending() || estop_request_;
  }
  /// Arm j is in the quiet hold (soft PD on filtered signals instead of the law).
  bool quiet(int j) const
  {
    return quiet_.quiet(j);
  }
  uint32_t faults() const
  {
    return safety_.latched();
  }
  const SafetyMonitor& safety() const
  {
    return safety_;
  }
  /// The stop readings of the last calibration (complete after Event::kCalibrationData; not
  /// written again until the next kCalibrate is accepted).
  const CalibrationData& calibrationData() const
  {
    return cal_.data();
  }
  const std::array<PotMap, 2>& potMaps() const
  {
    return est_.maps();
  }
  bool calibrated() const
  {
    return calibrated_;
  }
  /// Torque [N m] -> DAC counts at joint speed w [rad/s] (clamped to the DAC range).
  int16_t torqueToDac(double tau, double w) const
  {
    return motor_.dac(tau, w);
  }

private:
  // requests (handle): the refusal code, kOk when taken
  Event::Code refusal(bool needs_state) const;
  bool onReset(const Request& r);
  Event::Code onHold();
  void onAbort();
  Event::Code onMove(const Request& r);
  void onRunScript(const Request& r);
  Event::Code onCalibrate(const Request& r);
  void onApplyCalibration(const Request& r);
  // the pipeline (step)
  uint32_t estimate(const CycleInput& in);
  void reference(double t, Reference& r, std::array<double, 2>& tau_max);
  std::array<SlidingModeOutput, 2> law(const Reference& r, const std::array<double, 2>& tau_max);
  bool safety(const CycleInput& in, const Reference& r, uint32_t sensor_causes);
  void frame(bool enable, const std::array<SlidingModeOutput, 2>& out, skater_can::CommandFrame& cmd);
  void record(const CycleInput& in, const Reference& r, const std::array<SlidingModeOutput, 2>& out,
              const skater_can::CommandFrame& cmd, bool enable, CycleRecord& rec) const;
  // helpers
  bool tracking() const
  {
    return mode_ == Mode::kHold || mode_ == Mode::kMove || mode_ == Mode::kScript;
  }
  /// Where a new reference starts: the current one while tracking, else the arms.
  const std::array<double, 2>& referenceStart() const
  {
    return tracking() ? last_ref_.q : est_.q();
  }
  void pushEvent(const Event& e);
  void pushEvent(Event::Type type, uint32_t id, Event::Code code = Event::kOk, uint32_t faults = 0);
  /// Hands the followed script (if any) back to the non-RT side (Event::kRetired).
  void retireScript();
  void applyMaps(const std::array<PotMap, 2>& maps);
  void enterHold();
  /// Hold where the arms are (after a calibration, an abort of it, a new map).
  void holdHere();

  RigDynamics dyn_;
  ControllerParams p_;
  MotorOutput motor_;
  SafetyMonitor safety_;
  LimitAllowance allowance_;
  ResetHandshake reset_;
  StateEstimator est_;
  QuietHold quiet_;
  MoveReference move_;
  ScriptFollower script_;
  CalibrationMotion cal_;
  bool calibrated_ = false;
  Mode mode_ = Mode::kIdle;
  uint64_t cycle_ = 0;
  bool estop_request_ = false;
  uint32_t last_faults_ = 0;
  std::array<double, 2> hold_{ { 0, 0 } };  ///< the hold reference
  Reference last_ref_;                      ///< last cycle's reference
  double last_ref_time_ = 0.0;
  std::array<double, 2> joint_inertia_{ { 0, 0 } };  ///< this cycle's reduced inertia
  std::array<double, 2> applied_tau_{ { 0, 0 } };    ///< torque sent last cycle (0 when disabled)
  std::array<double, 2> still_tau_{ { 0, 0 } };      ///< torque that would have kept arm j still
  // outgoing events (fixed ring, drained every cycle by the loop)
  std::array<Event, 32> ev_{};
  std::size_t ev_head_ = 0, ev_tail_ = 0;
};

}  // namespace skater_driver
