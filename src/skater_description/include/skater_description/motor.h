// The arm motors' drive chain as one set of constants: DC servo motor and voltage amplifier
// (direct drive, Pittman DC servo class). The memo gives none of these numbers; they are
// assumptions documented in skater_sim/doc/sim.md. The simulator turns the box's DAC output into
// torque with them and the driver inverts the same chain; this struct is their one home. The
// DAC itself (counts, volts per count) is the box's and lives in skater_can/protocol.h.
//   V = clamp(amp_gain * V_dac, +-supply_voltage),  tau = torque_constant (V - back_emf omega) / resistance
#pragma once

#include "skater_description/rig_physics_table.h"

#include <string>

namespace skater_description
{
struct MotorParams
{
  double torque_constant = 0.0435;  ///< K_t [N m/A]
  double back_emf = 0.0435;         ///< K_e [V s/rad] (= K_t in SI)
  double resistance = 2.0;          ///< winding resistance [ohm]
  double rotor_inertia =
      rig_physics::rigValue("motor/rotor_inertia");  ///< turns with the arm [kg m^2] (rig_physics.yaml)
  double amp_gain = 3.0;                             ///< amplifier voltage gain [V/V]
  double supply_voltage = 24.0;                      ///< amplifier saturation [V]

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
