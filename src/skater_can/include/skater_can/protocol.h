// The interface box's CAN protocol, version 2: identifiers, payload lengths, rates, signal
// ranges and the plain structs the codec turns into frames. The DBC file
// (dbc/skater_box.dbc) is the source of truth; test_codec and the cantools cross-check hold
// this header to it. Timing rules: doc/protocol.md.
#pragma once

#include <array>
#include <cstdint>

namespace skater_can
{
/// Protocol version carried in every Heartbeat (DBC attribute ProtocolVersion).
constexpr uint8_t kProtocolVersion = 2;

// Identifiers (11-bit, lower = higher bus priority).
constexpr uint32_t kEmergencyId = 0x080;  ///< box -> driver, on a fault event
constexpr uint32_t kCommandId = 0x100;    ///< driver -> box, 2500 Hz, clocks the loop
constexpr uint32_t kSensorId = 0x180;     ///< box -> driver, one answer per valid command
constexpr uint32_t kHeartbeatId = 0x700;  ///< box -> driver, 10 Hz

// Payload lengths (bytes), packed to the real signal widths.
constexpr uint8_t kEmergencyDlc = 4;
constexpr uint8_t kCommandDlc = 5;
constexpr uint8_t kSensorDlc = 7;
constexpr uint8_t kHeartbeatDlc = 8;

// Cycle times (DBC GenMsgCycleTime is in ms; the command period is 0.4 ms).
constexpr uint32_t kCommandPeriodUs = 400;  ///< 2500 Hz
/// The cycle time [s], its one home (= 4e-4 exactly rounded).
constexpr double kCommandPeriod = kCommandPeriodUs / 1e6;
constexpr double kCommandRate = 1e6 / kCommandPeriodUs;  ///< [Hz]
constexpr uint32_t kHeartbeatPeriodMs = 100;             ///< 10 Hz
constexpr uint32_t kEmergencyInhibitMs = 10;             ///< at most one Emergency per 10 ms

// Signal ranges.
constexpr int16_t kSetpointMin = -2047;              ///< DAC counts (12-bit signed; -2048 is reserved)
constexpr int16_t kSetpointMax = 2047;               ///< DAC counts
constexpr double kDacVoltsPerCount = 10.0 / 2048.0;  ///< +-10 V bipolar 12-bit DAC
constexpr uint16_t kAdcMax = 4095;                   ///< 12-bit ADC, unipolar counts 0..4095
constexpr uint8_t kWatchdogMin100us = 4;             ///< 0.4 ms = one command period
constexpr uint8_t kWatchdogMax100us = 250;           ///< 25.0 ms
constexpr uint8_t kWatchdogDefault100us = 20;        ///< 2.0 ms = 5 command periods

/// One cycle's command, driver -> box (ID 0x100, DLC 5).
struct CommandFrame
{
  uint8_t seq = 0;  ///< +1 (mod 256) per cycle
  /// Motor amplifier set-points in DAC counts, [kSetpointMin, kSetpointMax];
  /// volts = counts * kDacVoltsPerCount. Index 0 = arm1_joint, 1 = arm2_joint.
  std::array<int16_t, 2> setpoint{ { 0, 0 } };
  bool enable = false;       ///< amplifiers on (ignored while a fault is latched)
  bool estop = false;        ///< software emergency stop: motors off, kEstopCommand latched
  bool clear_fault = false;  ///< clears latched faults; honoured only with enable == false
};

/// The box's answer to a command, box -> driver (ID 0x180, DLC 7).
struct SensorFrame
{
  uint8_t seq_echo = 0;  ///< seq of the command this sample answers
  /// Potentiometer ADC counts 0..kAdcMax; index 0 = arm1_joint, 1 = arm2_joint.
  std::array<uint16_t, 2> pot{ { 0, 0 } };
  uint16_t encoder = 0;         ///< free-joint quadrature count modulo 2^16 (see EncoderUnwrapper)
  bool motors_enabled = false;  ///< amplifiers are on in this sample
  bool fault_latched = false;   ///< a fault is latched (details in Heartbeat/Emergency)
  bool estop_active = false;    ///< an emergency stop (command or button) is in force
  bool seq_anomaly = false;     ///< this command's seq was not last+1 (frames lost)
  /// The box has not been acknowledged since it powered up (v2): set from power-up until it
  /// accepts a Command with ClearFault = 1 and Enable = 0; Enable is ignored while it is set.
  /// A driver that sees it after its own acknowledgement knows the box was reset.
  bool power_up = false;
};

/// Box state machine (Heartbeat.BoxState).
enum class BoxState : uint8_t
{
  kInit = 0,      ///< powered up, no valid command yet
  kDisabled = 1,  ///< commands arriving, amplifiers off
  kEnabled = 2,   ///< amplifiers on
  kFault = 3,     ///< a fault is latched, amplifiers off until cleared
};
constexpr uint8_t kBoxStateMax = 3;

/// Fault flag bits (Heartbeat.FaultFlags, Emergency.FaultFlags). Bits 11..15 are reserved.
namespace fault
{
constexpr uint16_t kWatchdog = 1U << 0;      ///< no valid command within the watchdog time
constexpr uint16_t kEstopCommand = 1U << 1;  ///< CommandFrame.estop seen
constexpr uint16_t kEstopButton = 1U << 2;   ///< the box's hardware stop button
constexpr uint16_t kOvercurrent1 = 1U << 3;  ///< arm1 amplifier current limit
constexpr uint16_t kOvercurrent2 = 1U << 4;  ///< arm2 amplifier current limit
constexpr uint16_t kPotRange1 = 1U << 5;     ///< arm1 pot reading outside the wired range
constexpr uint16_t kPotRange2 = 1U << 6;     ///< arm2 pot reading outside the wired range
constexpr uint16_t kEncoder = 1U << 7;       ///< encoder quadrature error
constexpr uint16_t kSequence = 1U << 8;      ///< a command arrived repeated or out of order
constexpr uint16_t kBadFrame = 1U << 9;      ///< a command frame failed to decode
constexpr uint16_t kBusError = 1U << 10;     ///< the box's controller saw error-passive/bus-off
constexpr uint16_t kDefinedMask = 0x07FF;
}  // namespace fault

/// Box status, box -> driver (ID 0x700, DLC 8, 10 Hz).
struct Heartbeat
{
  uint8_t protocol_version = kProtocolVersion;     ///< must equal kProtocolVersion
  uint8_t counter = 0;                             ///< +1 (mod 256) per heartbeat
  uint16_t fault_flags = 0;                        ///< fault:: bits currently latched
  uint8_t watchdog_100us = kWatchdogDefault100us;  ///< watchdog time, 0.1 ms units [4, 250]
  BoxState state = BoxState::kInit;
  uint16_t bad_frames = 0;  ///< command frames rejected since power-up, modulo 2^16
};

/// Why an Emergency was sent (Emergency.FaultCode). 0 = all faults cleared.
enum class FaultCode : uint8_t
{
  kCleared = 0,
  kWatchdog = 1,
  kEstopCommand = 2,
  kEstopButton = 3,
  kOvercurrent = 4,
  kPotRange = 5,
  kEncoder = 6,
  kBadFrame = 7,
  kBusError = 8,
};
constexpr uint8_t kFaultCodeMax = 8;

/// Fault event, box -> driver (ID 0x080, DLC 4), sent when a fault latches or all clear.
struct Emergency
{
  FaultCode code = FaultCode::kCleared;
  uint16_t fault_flags = 0;  ///< fault:: bits latched after this event
  uint8_t counter = 0;       ///< +1 (mod 256) per emergency frame
};

}  // namespace skater_can
