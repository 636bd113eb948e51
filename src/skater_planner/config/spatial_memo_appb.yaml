# The matrices PRINTED in the memo's App. B (Example Satellite 1), kept only to compare them with
# the values computed from the stated geometry (skater_planner.spatial.appb, doc/spatial.md).
# Nothing in the planner reads these numbers. Units: kg, m, kg m^2.
eps12: 22.2
eps23: 22.2
eps13: 8.88
J11: [[0.32, 0, 0], [0, 13.5, 0], [0, 0, 13.5]]     # = J33 ("inertial matrixes")
J22: [[14.5, 0, 0], [0, 14.5, 0], [0, 0, 12.5]]
M11: [[0.32, 0, 0], [0, 21.3, 0], [0, 0, 21.3]]     # = M33
M22: [[14.5, 0, 0], [0, 34.4, 0], [0, 0, 32.4]]
M12: [[0, 0, 0], [0, 0, -0.5], [0, 0.5, 0]]         # M12 = -M23 = -M13
K12: [[0, 0, 0], [0, 0, 19.9], [0, -19.9, 0]]
K13: [[0, 0, 0], [0, 0, -4.4], [0, 4.4, 0]]
K23: [[0, 0, 0], [0, 0, -2.3], [0, 2.3, 0]]
