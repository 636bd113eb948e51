// Torque <-> DAC counts through the motor model (doc/control.md §4): a voltage amplifier driving
// a DC motor, V = R tau / Kt + Ke w, counts = V / (amp_gain kDacVoltsPerCount), clipped to the
// supply and the DAC range; and back, the torque those counts give at speed w. ROS-free, RT-safe.
#pragma once

#include <skater_description/motor.h>

#include <cstdint>

namespace skater_driver
{
class MotorOutput
{
public:
  explicit MotorOutput(const skater_description::MotorParams& m) : m_(m)
  {
  }
  /// Torque [N m] -> DAC counts at joint speed w [rad/s] (clamped; non-finite -> 0).
  int16_t dac(double tau, double w) const;
  /// What the motor gets from `counts` at speed w [N m]: Kt (V - Ke w) / R (the supply clamp is
  /// already in the counts).
  double torque(int16_t counts, double w) const;
  const skater_description::MotorParams& params() const
  {
    return m_;
  }

private:
  skater_description::MotorParams m_;
};

}  // namespace skater_driver
