"""Prop. 2 kinematics and the bracket density xi (eq. 3.1/3.2): closed form vs finite
differences, vs the momentum null space, the sign convention, the singular set."""

import math
import unittest

import numpy as np

from skater_description import model
from skater_planner.curves import FourierLoop
from skater_planner.figures import singular_set
from skater_planner.models import default_urdf, load_system
from skater_planner.reconstruction import line_integral
from skater_planner.systems import SkaterSystem

RNG = np.random.default_rng(7)


def systems():
    out = [load_system(m)[1] for m in ("pinned", "free")]
    memo = model.load_k(override=default_urdf().replace("urdf/skater.urdf", "config/memo_rig_k.yaml"))
    out.append(SkaterSystem(memo, "memo"))
    return out


class TestKinematics(unittest.TestCase):
    def test_b_is_zero_momentum_velocity(self):
        """psi3' = b.u is the free-joint rate with zero angular momentum [1 1 1] M theta' = 0."""
        for s in systems():
            for _ in range(200):
                p1, p2 = RNG.uniform(0, 2 * math.pi, 2)
                u = RNG.normal(size=2)
                M = s.k.mass_matrix(p1, p2)
                # theta = (psi1 + psi3, psi3, psi2 + psi3): solve the momentum for psi3'
                e = np.ones(3)
                g = e @ M
                w3 = -(g[0] * u[0] + g[2] * u[1]) / g.sum()
                b1, b2 = s.b(p1, p2)
                self.assertAlmostEqual(w3, b1 * u[0] + b2 * u[1], places=13)

    def test_xi_closed_form_vs_finite_differences(self):
        for s in systems():
            P = RNG.uniform(0, 2 * math.pi, (2, 2000))
            fd = s.xi_fd(*P, h=1e-5)
            self.assertLess(np.max(np.abs(s.xi(*P) - fd)), 1e-8, s.name)
            (d11, d12), (d21, d22) = s.db(*P)
            h = 1e-6
            self.assertLess(np.max(np.abs(d12 - (s.b(P[0], P[1] + h)[0] - s.b(P[0], P[1] - h)[0]) / (2 * h))), 1e-8)
            self.assertLess(np.max(np.abs(d21 - (s.b(P[0] + h, P[1])[1] - s.b(P[0] - h, P[1])[1]) / (2 * h))), 1e-8)
            # eq. 3.2 as printed = db2/dpsi1 - db1/dpsi2 (the bracket of eq. 3.1)
            self.assertLess(np.max(np.abs(s.xi(*P) - (d21 - d12))), 1e-14)

    def test_sign_ccw_loop_gives_plus_integral_of_xi(self):
        """Small CCW circle: phase -> +xi(c) pi r^2; the memo's u = k (sin t, cos t) is CW."""
        for s in systems():
            for _ in range(20):
                c = RNG.uniform(0.5, 5.5, 2)
                x = s.xi(*c)
                if abs(x) < 1e-2:
                    continue
                r = 1e-3
                ph = line_integral(s, FourierLoop.circle(c, r))
                self.assertAlmostEqual(ph / (x * math.pi * r * r), 1.0, places=4)
                memo = line_integral(s, FourierLoop.circle(c, r, ccw=False))
                self.assertAlmostEqual(memo, -ph, places=15)

    def test_memo_prop4_sign_is_opposite(self):
        """Prop. 4's xi_P4 = db1/dpsi2 - db2/dpsi1 = -xi (documented in systems.py)."""
        s = systems()[0]
        P = RNG.uniform(0, 2 * math.pi, (2, 100))
        (_, d12), (d21, _) = s.db(*P)
        np.testing.assert_allclose(d12 - d21, -s.xi(*P), atol=1e-15)

    def test_singular_set(self):
        for s in systems():
            pts = singular_set(s, n=91)
            self.assertGreater(len(pts), 100)
            self.assertLess(np.max(np.abs(s.xi(pts[:, 0], pts[:, 1]))), 1e-12)
            for q in ((0, 0), (math.pi, 0), (0, math.pi), (math.pi, math.pi)):
                self.assertLess(abs(s.xi(*q)), 1e-15)
                self.assertLess(np.min(np.linalg.norm(pts - np.array(q), axis=1)), 0.08, (s.name, q))

    def test_symmetric_rig_zero_phase_around_folded_home(self):
        """Memo Fig. 3.3: loops around (0, 0) give no phase (xi is odd for the symmetric rig)."""
        s = systems()[0]
        for r in (0.1, 0.5, 1.0, 2.0):
            self.assertLess(abs(line_integral(s, FourierLoop.circle((0, 0), r))), 1e-14)


if __name__ == "__main__":
    unittest.main()
