# Rig physics that the URDF has no element for, and the allowed range of every free-joint and
# rotor parameter: the one home of these numbers for skater_sim (rigConfig, PhysicsConfig::validate)
# and skater_planner.friction (FreeJointParams). Read by skater_description.rig_physics (Python);
# doc/model.md, "Rig physics outside the URDF". Keys are skater_sim's ~physics option names.
# Units are SI and are named in `ranges` (`unit`).
#
# The URDF keeps what it has an element for: the kinetic Coulomb torque (free_joint <dynamics
# friction>) and the viscous damping (free_joint <dynamics damping>). skater_sim doc/sim.md §4
# gives the source of each value below (all assumptions: the memo gives none of them).

# The "rig" mode's values (skater_sim's memo-ideal mode has no friction, tether, tilt or rotor).
rig:
  free_joint/static_ratio: 1.25        # break-away / kinetic Coulomb torque [1]
  free_joint/stick_velocity: 1.0e-3    # Karnopp window: |psi3'| below it may stick [rad/s]
  free_joint/tether_stiffness: 1.0e-5  # ribbon cable, on the total winding [N m/rad]
  free_joint/tether_neutral: 0.0       # winding of zero tether torque [rad]
  free_joint/tilt_angle: 5.0e-4        # residual shaft tilt after levelling [rad]
  free_joint/tilt_direction: 0.0       # world azimuth of downhill [rad]
  motor/rotor_inertia: 2.4e-6          # each motor's rotor, turning with its arm [kg m^2]
  gravity: 9.81                        # [m/s^2]

# The arm motors and their amplifier (direct drive, Pittman DC servo class; assumptions, skater_sim
# doc/sim.md): the simulator turns the DAC output into torque with them, the driver inverts the
# same chain, the planner's time-optimal plans respect it. The DAC (counts, volts per count) is the
# box's: skater_can's DBC and protocol.h.
motor:
  torque_constant: 0.0435   # K_t [N m/A]
  back_emf: 0.0435          # K_e [V s/rad] (= K_t in SI)
  resistance: 2.0           # winding [ohm]
  amp_gain: 3.0             # amplifier voltage gain [V/V]
  supply_voltage: 24.0      # amplifier saturation [V]

# Allowed values: min..max, an end excluded where *_open is true; `at_least` names a key whose
# value is a further lower bound (break-away >= kinetic).
ranges:
  free_joint/coulomb_torque: {min: 0.0, max: 1.0, unit: N m}
  free_joint/static_torque: {min: 0.0, max: 1.0, unit: N m, at_least: free_joint/coulomb_torque}
  free_joint/static_ratio: {min: 1.0, max: 100.0, unit: "1"}
  free_joint/stick_velocity: {min: 0.0, min_open: true, max: 1.0, unit: rad/s}
  free_joint/damping: {min: 0.0, max: 1.0, unit: N m s/rad}
  free_joint/tether_stiffness: {min: 0.0, max: 1.0, unit: N m/rad}
  free_joint/tether_neutral: {min: -1.0e+4, max: 1.0e+4, unit: rad}
  free_joint/tilt_angle: {min: 0.0, max: 0.2, unit: rad}
  free_joint/tilt_direction: {min: -6.283185307179586, max: 6.283185307179586, unit: rad}
  motor/rotor_inertia: {min: 0.0, max: 1.0e-3, unit: kg m^2}
  motor/torque_constant: {min: 0.0, min_open: true, max: 10.0, unit: N m/A}
  motor/back_emf: {min: 0.0, max: 10.0, unit: V s/rad}
  motor/resistance: {min: 0.0, min_open: true, max: 1000.0, unit: ohm}
  motor/amp_gain: {min: 0.0, min_open: true, max: 100.0, unit: V/V}
  motor/supply_voltage: {min: 0.0, min_open: true, max: 200.0, unit: V}
  gravity: {min: 0.0, max: 20.0, unit: m/s^2}
