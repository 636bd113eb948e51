// The calibration motion of the controller's reference (the calibrate service, doc/driver.md):
// each arm in turn is driven slowly, with limited torque, to its lower and then its upper hard
// stop; once blocked and at rest there its pot readings are sampled; then it returns to the
// middle of its travel. The samples of one stop come from one rest: an arm that moves again
// (more than stall_motion) while being sampled discards them and settles anew. The readings are fitted on the non-real-time side
// (calibration_procedure.h). ROS-free, RT-safe: the readings' storage is part of the object.
#pragma once

#include "skater_driver/script.h"

#include <skater_description/planar_model.h>

#include <array>
#include <cstdint>

namespace skater_driver
{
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

/// Readings collected at the stops by the calibration motion (read after kCalibrationData).
struct CalibrationData
{
  std::array<std::array<int, 2>, 2> n{};  ///< [arm][stop lower/upper]
  std::array<std::array<std::array<double, kMaxCalSamples>, 2>, 2> counts{};
};

class CalibrationMotion
{
public:
  enum class Status : uint8_t
  {
    kRunning,
    kFailed,  ///< a stop (or the way back) took longer than params.timeout
    kDone,    ///< both arms sampled and back in the middle: data() is complete
  };

  /// @param limits the arms' URDF limits (the middle of the travel is their mean)
  /// @param period the loop's cycle [s]
  CalibrationMotion(const CalibrationParams& p, const std::array<skater_description::JointLimits, 2>& limits,
                    double period)
    : p_(p), limits_(limits), period_(period)
  {
  }

  /// Start with arm 1 toward its lower stop, at loop time t, the arms at q. Clears data().
  void start(uint32_t id, double t, const std::array<double, 2>& q);
  /// One cycle at loop time t with the arms at q reading pot. The arm not being calibrated holds
  /// `hold`; an arm back in the middle has its middle written into `hold`. r is the reference,
  /// tau_max is lowered to params.torque for the arm seeking a stop.
  Status step(double t, const std::array<double, 2>& q, const std::array<uint16_t, 2>& pot, std::array<double, 2>& hold,
              Reference& r, std::array<double, 2>& tau_max);

  const CalibrationData& data() const
  {
    return data_;
  }
  uint32_t id() const
  {
    return id_;
  }
  const CalibrationParams& params() const
  {
    return p_;
  }

private:
  /// Toward stop 0 (lower) or 1 (upper) of arm a: reference ahead of the arm, blocked = sampling.
  void seek(double t, double q, uint16_t pot, Reference& r, std::array<double, 2>& tau_max);
  /// Back to the middle; true once there.
  bool centre(double q, Reference& r);
  void next(double t, double q);

  CalibrationParams p_;
  std::array<skater_description::JointLimits, 2> limits_;
  double period_;
  int arm_ = 0, stop_ = 0;  // arm 0/1, stop 0 lower / 1 upper / 2 back to centre
  double ref_ = 0.0, t0_ = 0.0;
  int rest_ = 0;
  double anchor_ = 0.0;
  uint32_t id_ = 0;
  CalibrationData data_;
};

}  // namespace skater_driver
