// The protocol rules of doc/protocol.md as two small ROS-free state machines, so the box
// side (skater_sim playing the interface box) and the driver side (skater_driver) implement
// them once and identically:
//  - BoxProtocol: command acceptance (next / jump / repeat / out of order / invalid), the
//    watchdog, fault latching and clearing, BoxState, Sensor answers, Heartbeat and Emergency
//    scheduling. Physics (what the pots and encoder read) stays with the caller.
//  - DriverLink: Command sequencing, Sensor matching (fresh / late / repeated / out of
//    sequence / missing), encoder unwrapping, heartbeat timeout and version check, emergencies.
// Time is passed in (monotonic ns), nothing allocates after construction, nothing throws
// after construction: both are safe to call from a real-time loop.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>

#include "skater_can/codec.h"

namespace skater_can
{
/// Box-side settings. validate() throws std::invalid_argument naming key, value and range.
struct BoxConfig
{
  uint8_t watchdog_100us = kWatchdogDefault100us;  ///< [kWatchdogMin100us, kWatchdogMax100us]
  std::chrono::nanoseconds heartbeat_period = std::chrono::milliseconds(kHeartbeatPeriodMs);    ///< [10 ms, 1 s]
  std::chrono::nanoseconds emergency_inhibit = std::chrono::milliseconds(kEmergencyInhibitMs);  ///< >= 10 ms
  /// @throw std::invalid_argument for a value out of range (message names it)
  void validate() const;
};

/// What the box hardware (or the simulator's physics) reads at the instant of sampling.
struct BoxSample
{
  std::array<uint16_t, 2> pot{ { 0, 0 } };  ///< ADC counts 0..kAdcMax
  uint16_t encoder = 0;                     ///< encoder counter modulo 2^16
  /// fault:: bits the hardware asserts right now (kEstopButton, kOvercurrent1, ...); they latch.
  uint16_t hw_faults = 0;
};

/// Faults that latch until cleared; kSequence and kBadFrame are informational only.
constexpr uint16_t kLatchingFaults = fault::kWatchdog | fault::kEstopCommand | fault::kEstopButton |
                                     fault::kOvercurrent1 | fault::kOvercurrent2 | fault::kPotRange1 |
                                     fault::kPotRange2 | fault::kEncoder | fault::kBusError;

/// The Emergency FaultCode reported for the lowest set bit of `new_faults`.
FaultCode faultCodeOf(uint16_t new_faults);

class BoxProtocol
{
public:
  /// @throw std::invalid_argument if `config` fails validate()
  explicit BoxProtocol(const BoxConfig& config = BoxConfig());

  /// Handles one received frame at `now`. For a valid Command (doc/protocol.md rules 2-4) it
  /// applies the command and writes the Sensor answer (sampled = `sample`) to `answer` and
  /// returns true; otherwise (not a Command, invalid, repeated, out of order) returns false and
  /// nothing must be sent.
  bool onFrame(const Frame& in, std::chrono::nanoseconds now, const BoxSample& sample, Frame& answer);

  /// Call often (every command period or faster): runs the watchdog, latches `hw_faults`, and
  /// writes the frames due now (Emergency and/or Heartbeat) to `out`; returns how many (0..2).
  size_t poll(std::chrono::nanoseconds now, uint16_t hw_faults, std::array<Frame, 2>& out);

  /// Set-points to apply to the amplifiers (zero unless enabled and fault-free).
  const std::array<int16_t, 2>& setpoint() const
  {
    return setpoint_;
  }
  bool amplifiersOn() const
  {
    return state_ == BoxState::kEnabled;
  }
  BoxState state() const
  {
    return state_;
  }
  /// Not acknowledged since power-up (Sensor.PowerUp): Enable is ignored until a valid Command
  /// with ClearFault = 1 and Enable = 0 arrives.
  bool powerUp() const
  {
    return power_up_;
  }
  /// Largest sequence jump accepted (rule 4): the commands a watchdog period can lose, + 1.
  int maxJump() const
  {
    return seq_.maxJump();
  }
  uint16_t latchedFaults() const
  {
    return latched_;
  }
  /// Latched plus informational flags, as sent in Heartbeat.FaultFlags.
  uint16_t faultFlags() const
  {
    return static_cast<uint16_t>(latched_ | info_);
  }
  uint16_t badFrames() const
  {
    return bad_frames_;
  }
  const BoxConfig& config() const
  {
    return config_;
  }

private:
  void latch(uint16_t faults);
  void motorsOff();
  BoxConfig config_;
  std::chrono::nanoseconds watchdog_;
  SequenceTracker seq_;
  BoxState state_ = BoxState::kInit;
  bool power_up_ = true;
  uint16_t latched_ = 0;
  uint16_t info_ = 0;
  uint16_t bad_frames_ = 0;
  std::array<int16_t, 2> setpoint_{ { 0, 0 } };
  bool armed_ = false;  // watchdog armed by the first valid command
  std::chrono::nanoseconds last_valid_{ 0 };
  std::chrono::nanoseconds next_heartbeat_{ 0 };
  bool heartbeat_started_ = false;
  uint8_t heartbeat_counter_ = 0;
  bool emergency_pending_ = false;
  FaultCode emergency_code_ = FaultCode::kCleared;
  bool emergency_sent_once_ = false;
  std::chrono::nanoseconds last_emergency_{ 0 };
  uint8_t emergency_counter_ = 0;
};

/// Driver-side settings. validate() throws std::invalid_argument naming key, value and range.
struct DriverLinkConfig
{
  int max_missed = 5;  ///< consecutive cycles without a fresh Sensor before a comm fault, [1, 1000]
  std::chrono::nanoseconds heartbeat_timeout = std::chrono::milliseconds(3 * kHeartbeatPeriodMs);  ///< [150 ms, 10 s]
  /// Largest encoder rate the rig can produce [counts/s]; a larger step between two fresh
  /// Sensors is a sensor jump (not motion). 0 = no check. [0, 1e7]
  double encoder_max_rate = 0.0;
  /// Counts allowed on top of encoder_max_rate x elapsed (quantisation, one count), [1, 1000].
  int encoder_step_slack = 2;
  /// @throw std::invalid_argument for a value out of range (message names it)
  void validate() const;
};

/// Classification of a frame the driver received.
enum class LinkEvent : uint8_t
{
  kFreshSensor,      ///< the answer to this cycle's Command: use it
  kLateSensor,       ///< the answer to an earlier Command: stale, discarded
  kRepeatedSensor,   ///< same SeqEcho as the last accepted one: discarded
  kForeignSensor,    ///< SeqEcho matches no Command sent: discarded
  kHeartbeat,        ///< valid Heartbeat (box alive)
  kVersionMismatch,  ///< Heartbeat with another ProtocolVersion: never enable
  kEmergency,        ///< valid Emergency (see lastEmergency())
  kForeignCommand,   ///< a Command this driver did not send (another node commands the box)
  kInvalid,          ///< a protocol ID that failed to decode
  kIgnored,          ///< not a frame the driver consumes
};

/// What DriverLink holds against the box this cycle (endCycle()); each bit names one rule of
/// doc/protocol.md "Driver rules".
namespace link_fault
{
constexpr uint16_t kMissedSensors = 1U << 0;   ///< max_missed cycles in a row without a fresh Sensor
constexpr uint16_t kHeartbeatLost = 1U << 1;   ///< no valid Heartbeat for heartbeat_timeout
constexpr uint16_t kVersion = 1U << 2;         ///< the box speaks another ProtocolVersion
constexpr uint16_t kBoxReset = 1U << 3;        ///< Sensor.PowerUp after this driver's acknowledgement
constexpr uint16_t kForeignCommand = 1U << 4;  ///< a Command from another sender this cycle
constexpr uint16_t kEncoderJump = 1U << 5;     ///< encoder step beyond encoder_max_rate this cycle
constexpr uint16_t kBoxFault = 1U << 6;        ///< the fresh Sensor reports a latched fault / e-stop
}  // namespace link_fault

class DriverLink
{
public:
  /// @throw std::invalid_argument if `config` fails validate()
  explicit DriverLink(const DriverLinkConfig& config = DriverLinkConfig());

  /// Builds this cycle's Command (Seq assigned here, +1 per call). While commOk() is false,
  /// after a version mismatch, or while a box reset is unacknowledged, `enable` is forced off
  /// and the set-points to 0. Returns the encode result (out of range set-points: nothing
  /// changes, Seq not consumed).
  Result makeCommand(const std::array<int16_t, 2>& setpoint, bool enable, bool estop, bool clear_fault,
                     std::chrono::nanoseconds now, Frame& out);

  /// Classifies a received frame and updates the link state.
  LinkEvent onFrame(const Frame& in, std::chrono::nanoseconds now);

  /// Call at this cycle's deadline: counts a miss if no fresh Sensor arrived since the last
  /// makeCommand(). Returns commOk().
  bool endCycle(std::chrono::nanoseconds now);

  /// link_fault bits in force at the last endCycle(): conditions (missed sensors, heartbeat,
  /// version, box reset, box fault) and this cycle's events (foreign Command, encoder jump).
  uint16_t faults() const
  {
    return faults_;
  }
  /// A fresh Sensor arrived in this cycle (since the last makeCommand()).
  bool freshThisCycle() const
  {
    return fresh_this_cycle_;
  }

  /// False after max_missed consecutive misses, a heartbeat timeout, or before the first
  /// heartbeat and fresh Sensor. Recovers once both are seen again.
  bool commOk() const
  {
    return comm_ok_;
  }
  bool versionMismatch() const
  {
    return version_mismatch_;
  }
  /// The version the box's last Heartbeat carried (kProtocolVersion until one says otherwise).
  uint8_t boxVersion() const
  {
    return box_version_;
  }
  /// This driver has acknowledged the box's power-up (seen Sensor.PowerUp = 0).
  bool acknowledged() const
  {
    return acknowledged_;
  }
  const SensorFrame& lastSensor() const
  {
    return sensor_;
  }
  /// Continuous free-joint encoder count (unwrapped over every fresh Sensor). Re-homed on a box
  /// reset and on an encoder jump so that it continues from the last plausible count: the
  /// jump's counts are not motion (the box's counter restarted or miscounted).
  int64_t encoderCount() const
  {
    return encoder_count_;
  }
  /// Counts removed by re-homing so far (box resets and encoder jumps).
  int64_t encoderRehomed() const
  {
    return rehomed_;
  }
  const Heartbeat& lastHeartbeat() const
  {
    return heartbeat_;
  }
  const Emergency& lastEmergency() const
  {
    return emergency_;
  }

  struct Counters
  {
    uint64_t fresh = 0, late = 0, repeated = 0, foreign = 0, missed = 0, invalid = 0, box_seq_anomalies = 0,
             heartbeats = 0, emergencies = 0, comm_faults = 0, foreign_commands = 0, box_resets = 0, encoder_jumps = 0,
             version_mismatches = 0;
  };
  const Counters& counters() const
  {
    return counters_;
  }

private:
  void freshSensor(const SensorFrame& s, std::chrono::nanoseconds now);
  DriverLinkConfig config_;
  uint8_t next_seq_ = 0;
  bool sent_any_ = false;
  uint8_t current_seq_ = 0;
  bool fresh_this_cycle_ = false;
  bool have_last_echo_ = false;
  uint8_t last_echo_ = 0;
  int missed_in_row_ = 0;
  bool comm_ok_ = false;
  bool version_mismatch_ = false;
  uint8_t box_version_ = kProtocolVersion;
  bool heartbeat_seen_ = false;
  std::chrono::nanoseconds last_heartbeat_{ 0 };
  std::chrono::nanoseconds first_command_{ 0 };
  bool acknowledged_ = false;
  bool box_reset_ = false;  // PowerUp seen after the acknowledgement, not yet acknowledged again
  uint16_t events_ = 0;     // link_fault event bits since the last endCycle()
  uint16_t faults_ = 0;
  bool have_fresh_time_ = false;
  std::chrono::nanoseconds last_fresh_{ 0 };
  int64_t encoder_count_ = 0;
  int64_t encoder_offset_ = 0;
  int64_t rehomed_ = 0;
  SensorFrame sensor_;
  Heartbeat heartbeat_;
  Emergency emergency_;
  EncoderUnwrapper encoder_;
  Counters counters_;
  void updateComm(std::chrono::nanoseconds now);
};

}  // namespace skater_can
