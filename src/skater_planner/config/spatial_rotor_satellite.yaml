# A rigid satellite with two symmetric momentum wheels (memo §5.1), used by the tests, the
# benchmark and `scripter3d satellite`. Inertias about the centres of mass [kg m^2], body frame.
# Rotors: spin axis, axial and transverse moments (symmetric about the axis, Assumption 1).
name: rotor_satellite
body_inertia: [[12.0, 0.5, 0.0], [0.5, 15.0, 0.3], [0.0, 0.3, 18.0]]
rotors:
  - {axis: [1.0, 0.0, 0.0], axial: 0.6, transverse: 0.35}
  - {axis: [0.0, 0.8, 0.6], axial: 0.5, transverse: 0.3}
max_rate: 20.0   # [rad/s] peak rotor rate used to time the manoeuvres
