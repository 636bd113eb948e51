// Torque <-> DAC counts (motor_output.h).
#include "skater_driver/motor_output.h"

#include <skater_can/protocol.h>

#include <algorithm>
#include <cmath>

namespace skater_driver
{
int16_t MotorOutput::dac(double tau, double w) const
{
  double v = m_.resistance * tau / m_.torque_constant + m_.back_emf * w;
  if (!std::isfinite(v))
    return 0;
  v = std::max(-m_.supply_voltage, std::min(m_.supply_voltage, v));
  const double counts = std::round(v / (m_.amp_gain * skater_can::kDacVoltsPerCount));
  return static_cast<int16_t>(
      std::max<double>(skater_can::kSetpointMin, std::min<double>(skater_can::kSetpointMax, counts)));
}

double MotorOutput::torque(int16_t counts, double w) const
{
  return m_.torque_constant * (counts * skater_can::kDacVoltsPerCount * m_.amp_gain - m_.back_emf * w) / m_.resistance;
}

}  // namespace skater_driver
