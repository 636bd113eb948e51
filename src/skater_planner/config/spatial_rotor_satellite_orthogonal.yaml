# Satellite with two identical, orthogonally mounted rotors and a body whose inertia makes
# b1, b2 orthogonal and equal in length: the minimum-effort case of §5.1.2 (circles on S^2).
name: rotor_satellite_orthogonal
body_inertia: [10.0, 10.0, 14.0]
rotors:
  - {axis: [1.0, 0.0, 0.0], axial: 0.5, transverse: 0.3}
  - {axis: [0.0, 1.0, 0.0], axial: 0.5, transverse: 0.3}
max_rate: 20.0
