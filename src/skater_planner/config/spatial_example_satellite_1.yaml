# Example Satellite 1 (memo App. B): the 180 kg anthropomorphic robot, three linked rigid bodies.
# The one home of its physical numbers: the planner, the CLI and the URDF generator
# (scripts/spatial_urdf -> urdf/spatial_example_satellite_1.urdf) all read this file.
# Stated geometry: arms 1 m long, 40 kg, about 25 cm diameter; main body a 100 kg cylinder
# 1 m in diameter and 1 m high. Homogeneous solids. Home = fully extended, arms along x.
name: example_satellite_1
bodies:
  arm1: {mass: 40.0, shape: cylinder, radius: 0.125, length: 1.0, axis: x}
  body: {mass: 100.0, shape: cylinder, radius: 0.5, length: 1.0, axis: z}
  arm2: {mass: 40.0, shape: cylinder, radius: 0.125, length: 1.0, axis: x}
joints:            # [m]; r_i from the body's centre of mass, d_i from the shoulder (App. B)
  r1: [-0.5, 0.0, 0.0]
  r3: [0.5, 0.0, 0.0]
  d1: [-0.5, 0.0, 0.0]
  d3: [0.5, 0.0, 0.0]
limits:
  shoulder_max_angle: 2.0   # [rad] largest shoulder rotation from the extended home
