// The arm motors' drive chain as one set of constants: DC servo motor and voltage amplifier
// (direct drive, Pittman DC servo class). The memo gives none of these numbers; they are
// assumptions documented in skater_sim/doc/sim.md. The simulator turns the box's DAC output into
// torque with them and the driver inverts the same chain; this struct is their one home. The
// DAC itself (counts, volts per count) is the box's and lives in skater_can/protocol.h.
//   V = clamp(amp_gain * V_dac, +-supply_voltage),  tau = torque_constant (V - back_emf omega) / resistance
#pragma once

#include "skater_description/rig_physics.h"

#include <string>

namespace skater_description
{
struct MotorParams
{
  // the values: config/rig_physics.yaml (motor: and rig: motor/rotor_inertia), via its C++ table
  double torque_constant = rig_physics::value("motor/torque_constant");  ///< K_t [N m/A]
  double back_emf = rig_physics::value("motor/back_emf");                ///< K_e [V s/rad]
  double resistance = rig_physics::value("motor/resistance");            ///< winding [ohm]
  double rotor_inertia = rig_physics::value("motor/rotor_inertia");      ///< turns with the arm [kg m^2]
  double amp_gain = rig_physics::value("motor/amp_gain");                ///< amplifier gain [V/V]
  double supply_voltage = rig_physics::value("motor/supply_voltage");    ///< amplifier saturation [V]

  /// Stall torque at the supply clamp [N m].
  double stallTorque() const
  {
    return torque_constant * supply_voltage / resistance;
  }

  /// @param prefix the parameter namespace used in messages (e.g. "motor/")
  /// @throw std::invalid_argument naming prefix + key, the value and the allowed range.
  void validate(const std::string& prefix = "motor/") const;
};
}  // namespace skater_description
