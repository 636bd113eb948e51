#!/usr/bin/env python3
"""Step 3's building block with the planar planner of issue 3 (skater_planner.planner): its
script, planned for the planar restriction of Example Satellite 1 (k_ij from the 3-D bodies),
turns the 3-D body by the requested angle about the restriction axis when the full 3-D
kinematics are integrated along it. (The 3-D planner itself uses the vectorised loops of
spatial/planar.py; this checks that both planners see the same planar system.)"""

import math
import os
import sys
import unittest

import numpy as np

try:
    import skater_planner.spatial  # noqa: F401
except ImportError:  # source tree without a catkin build
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
from skater_planner.spatial import appb, so3
from skater_planner.spatial.planar import PlanarLoops, planar_coefficients


class TestPlanarReuse(unittest.TestCase):
    def test_issue3_planner_script_in_3d(self):
        from skater_planner.planner import Planner, PlannerConfig
        from skater_planner.systems import SkaterSystem

        m = appb.example_satellite_1()
        nA, _ = m.planar_axes()
        k = planar_coefficients(m.planar_k(nA))
        lim = m.limits.max_angle
        cfg = PlannerConfig(lower=(-lim, -lim), upper=(lim, lim), margin=0.05).validate()
        planner = Planner(SkaterSystem(k, name="sat1_planar_A"), cfg)
        target = 0.7
        plan = planner.plan_reorient((0.0, 0.0, 0.0), target, target_shape=(0.0, 0.0))
        T = plan.script.duration
        n = 4000
        t = so3.magnus4_nodes(0.0, T, n)
        p, v, _ = plan.script.eval(t)
        p, v = np.asarray(p), np.asarray(v)
        if p.shape[0] == 2:
            p, v = p.T, v.T
        S1, S3 = so3.rot(nA, p[:, 0]), so3.rot(nA, p[:, 1])
        w2 = m.omega2(S1, S3, v[:, :1] * nA, v[:, 1:] * nA)
        R2 = so3.magnus4(np.eye(3), w2, 0.0, T)
        self.assertLess(float(so3.geodesic_distance(R2, so3.rot(nA, target))), 1e-6)
        self.assertLessEqual(float(np.abs(p).max()), lim)
        # and our own loops reach the same planar phase per loop order of magnitude
        mine = PlanarLoops(m.planar_k(nA), lim - 0.05)
        self.assertGreater(abs(mine.phase_max), 0.05)
        self.assertTrue(math.isfinite(plan.predicted_final_psi3))


if __name__ == "__main__":
    unittest.main()
