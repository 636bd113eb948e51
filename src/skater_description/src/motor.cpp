// MotorParams' ranges (motor.h): the one place they are checked, for the simulator and the driver.
#include "skater_description/motor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace skater_description
{
namespace
{
void check(bool ok, const std::string& key, double value, const char* range)
{
  if (ok)
    return;
  std::ostringstream os;
  os.precision(6);
  os << "parameter '" << key << "' = " << value << " is out of range; allowed " << range;
  throw std::invalid_argument(os.str());
}
bool in(double v, double lo, double hi, bool open_lo)
{
  return std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi;
}
}  // namespace

void MotorParams::validate(const std::string& prefix) const
{
  check(in(torque_constant, 0, 10, true), prefix + "torque_constant", torque_constant, "(0, 10] N m/A");
  check(in(back_emf, 0, 10, false), prefix + "back_emf", back_emf, "[0, 10] V s/rad");
  check(in(resistance, 0, 1e3, true), prefix + "resistance", resistance, "(0, 1000] ohm");
  check(in(amp_gain, 0, 100, true), prefix + "amp_gain", amp_gain, "(0, 100] V/V");
  check(in(supply_voltage, 0, 200, true), prefix + "supply_voltage", supply_voltage, "(0, 200] V");
}
}  // namespace skater_description
