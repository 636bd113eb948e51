// The driver's safety checks, evaluated once per cycle in the real-time loop. Every fault latches,
// the loop zeroes the motors in the same cycle, and only an explicit reset clears it, and only
// once its cause is gone (issue #6 "Safety").
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace skater_driver
{
/// Fault bits (latched and "cause present" words use the same bits).
namespace fault
{
constexpr uint32_t kMissingFrames = 1U << 0;      ///< no valid sensor frame for more than N cycles
constexpr uint32_t kSequence = 1U << 1;           ///< sensor seq echo mismatched for more than M cycles
constexpr uint32_t kPotRange = 1U << 2;           ///< pot counts outside the calibrated range (wire break)
constexpr uint32_t kTracking = 1U << 3;           ///< |q_d - q| above the bound
constexpr uint32_t kCommandLimit = 1U << 4;       ///< commanded angle beyond limits - margin
constexpr uint32_t kMeasuredLimit = 1U << 5;      ///< measured angle beyond limits - margin
constexpr uint32_t kBoxFault = 1U << 6;           ///< the box reports a latched fault / emergency
constexpr uint32_t kBusOff = 1U << 7;             ///< CAN bus-off / transport failure
constexpr uint32_t kEstop = 1U << 8;              ///< software emergency stop
constexpr uint32_t kHeartbeatLost = 1U << 9;      ///< no valid box heartbeat for the link's heartbeat_timeout
constexpr uint32_t kVersion = 1U << 10;           ///< the box speaks another ProtocolVersion
constexpr uint32_t kBoxReset = 1U << 11;          ///< the box power-cycled (Sensor.PowerUp after our acknowledgement)
constexpr uint32_t kForeignCommander = 1U << 12;  ///< a Command on the bus that this driver did not send
constexpr uint32_t kSensorJump = 1U << 13;        ///< encoder or pot step beyond what the rig can do in one sample
constexpr uint32_t kSensorStuck = 1U << 14;       ///< a pot that does not move while its motor's torque would move it
constexpr uint32_t kCount = 15;
}  // namespace fault

/// Name of one fault bit ("missing_frames", ...); "" for an unknown bit.
const char* faultName(uint32_t bit);
/// Comma-separated names of all set bits, "none" if zero. Allocates (not for the RT loop).
std::string faultNames(uint32_t bits);
/// What one fault bit means and what to look at ("" for an unknown bit).
const char* faultMeaning(uint32_t bit);
/// For a user: each set bit's name and meaning ("name: meaning; ..."), then how to clear the
/// latch (kClearFault). Allocates (not for the RT loop).
std::string faultAdvice(uint32_t bits);
/// How a latched fault is cleared.
constexpr const char* kClearFault = "clear it with the driver's reset service (rosservice call /skater_driver/reset, "
                                    "or `reset` in rosrun "
                                    "skater_driver monitor) once the cause is gone; reset refuses while it is present";

/// Thresholds of the detectors.
struct SafetyConfig
{
  int max_missed_frames = 5;        ///< kMissingFrames after more than this many cycles in a row
  int max_sequence_errors = 3;      ///< kSequence after more than this many mismatches in a row
  double tracking_error_max = 0.3;  ///< [rad]
  double limit_margin = 0.02;       ///< [rad] inside the URDF limits
  /// Joint limits [rad]: the Controller sets them from the URDF (its RigDynamics); no default.
  std::array<double, 2> lower{ { 0.0, 0.0 } };
  std::array<double, 2> upper{ { 0.0, 0.0 } };
  /// Pot counts a healthy sensor can give, per arm: [min, max] (from the calibration + slack).
  std::array<std::array<double, 2>, 2> pot_counts{ { { { 0.0, 4095.0 } }, { { 0.0, 4095.0 } } } };
};

/// Inputs of one cycle.
struct SafetyInput
{
  bool frame_received = false;  ///< a valid sensor frame arrived this cycle
  bool sequence_ok = true;      ///< its seq echo matched the command it answers
  std::array<double, 2> pot_counts{ { 0.0, 0.0 } };
  std::array<double, 2> q{ { 0.0, 0.0 } };    ///< measured [rad]
  std::array<double, 2> q_d{ { 0.0, 0.0 } };  ///< commanded (reference) [rad]
  bool tracking_active = false;               ///< reference tracking on (not idle, not calibrating)
  /// A reference that starts outside the band (a move away from a stop the arm rests at) may stay
  /// as far out as it started: per joint, the commanded check uses min(lower + margin, allow_lo)
  /// and max(upper - margin, allow_hi). Default: the band itself.
  std::array<double, 2> allow_lo{ { 1e300, 1e300 } };
  std::array<double, 2> allow_hi{ { -1e300, -1e300 } };
  bool limits_active = true;  ///< off while calibrating (the arms go to the hard stops)
  bool box_fault = false;
  bool bus_off = false;
  bool estop_request = false;  ///< a software e-stop was requested (consumed by the detector)
  /// Causes found elsewhere this cycle (the link's and the sensor checks' fault:: bits).
  uint32_t other_causes = 0;
};

/// SafetyInput's allow_lo/allow_hi over time: a reference that starts outside the band (a move
/// or hold from a stop the arm rests at) may stay as far out as it started; the allowance
/// shrinks back to the band for good as soon as the reference is inside it. RT-safe.
class LimitAllowance
{
public:
  /// Allow the reference to start at q (the arms' angles when tracking begins).
  void allowFrom(const std::array<double, 2>& q)
  {
    lo_ = q;
    hi_ = q;
  }
  /// This cycle's reference q_d against the band [lo, hi] per joint.
  void update(const std::array<double, 2>& q_d, const std::array<double, 2>& lo, const std::array<double, 2>& hi)
  {
    for (int j = 0; j < 2; ++j)
    {
      if (q_d[j] >= lo[j])
        lo_[j] = 1e300;
      if (q_d[j] <= hi[j])
        hi_[j] = -1e300;
    }
  }
  const std::array<double, 2>& lo() const
  {
    return lo_;
  }
  const std::array<double, 2>& hi() const
  {
    return hi_;
  }

private:
  std::array<double, 2> lo_{ { 1e300, 1e300 } }, hi_{ { -1e300, -1e300 } };
};

/// The detectors with their latch. RT-safe: no allocation.
class SafetyMonitor
{
public:
  explicit SafetyMonitor(const SafetyConfig& c = SafetyConfig()) : c_(c)
  {
  }
  void configure(const SafetyConfig& c)
  {
    c_ = c;
  }
  const SafetyConfig& config() const
  {
    return c_;
  }

  /// Evaluate one cycle. @return the latched word after this cycle (non-zero = motors off).
  uint32_t update(const SafetyInput& in);
  /// Clear the latch if no cause is present now (in the last update()).
  /// @return true if cleared; false leaves the latch as is (see causes()).
  bool reset();

  uint32_t latched() const
  {
    return latched_;
  }
  uint32_t causes() const
  {
    return causes_;
  }  ///< causes present in the last update()
  /// Which bit latched first since the last reset (0 if none).
  uint32_t firstFault() const
  {
    return first_;
  }
  int missedFrames() const
  {
    return missed_;
  }

private:
  SafetyConfig c_;
  uint32_t latched_ = 0;
  uint32_t causes_ = 0;
  uint32_t first_ = 0;
  int missed_ = 0;
  int seq_errors_ = 0;
  /// measured-limit check (only while tracking: with the motors off the driver cannot act) armed
  /// per joint once the joint has been inside the safe band, so an arm resting at a stop can be
  /// driven back in.
  std::array<bool, 2> limit_armed_{ { false, false } };
};

}  // namespace skater_driver
