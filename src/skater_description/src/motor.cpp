// MotorParams' check (motor.h) against the ranges of config/rig_physics.yaml.
#include "skater_description/motor.h"

#include "skater_description/rig_physics.h"

namespace skater_description
{
void MotorParams::validate(const std::string& prefix) const
{
  rig_physics::check("motor/torque_constant", torque_constant, prefix + "torque_constant");
  rig_physics::check("motor/back_emf", back_emf, prefix + "back_emf");
  rig_physics::check("motor/resistance", resistance, prefix + "resistance");
  rig_physics::check("motor/amp_gain", amp_gain, prefix + "amp_gain");
  rig_physics::check("motor/supply_voltage", supply_voltage, prefix + "supply_voltage");
}
}  // namespace skater_description
