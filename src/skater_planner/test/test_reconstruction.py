"""Reconstruction (eq. 3.3): line integral of b vs area integral of xi, the memo's three cases."""

import math
import unittest

import numpy as np

from skater_planner.curves import Composite, FourierLoop, Line, polygon
from skater_planner.models import load_system
from skater_planner.reconstruction import area_integral, line_integral, open_path_phase
from skater_planner.systems import UnicycleSystem

RNG = np.random.default_rng(3)
SYS = [load_system(m)[1] for m in ("pinned", "free")]


def random_loop(harm=3):
    c = RNG.uniform(1.5, 4.5, 2)
    A = RNG.normal(scale=0.3, size=(harm, 2)) / np.arange(1, harm + 1)[:, None]
    B = RNG.normal(scale=0.3, size=(harm, 2)) / np.arange(1, harm + 1)[:, None]
    return FourierLoop(c, A, B)


class TestReconstruction(unittest.TestCase):
    def test_case1_simple_loops(self):
        for s in SYS:
            for _ in range(30):
                lp = random_loop()
                li, ai = line_integral(s, lp), area_integral(s, lp)
                self.assertLess(abs(li - ai), 1e-9, (li, ai))
                self.assertLess(abs(area_integral(s, lp, about=lp.c + 0.7) - ai), 1e-9)
                # reversing the loop flips the sign (case 1)
                self.assertLess(abs(line_integral(s, lp.reversed()) + li), 1e-12)
            sq = polygon([(1, 1), (3, 1), (3, 4), (1, 4)])
            self.assertLess(abs(line_integral(s, sq) - area_integral(s, sq)), 1e-9)

    def test_case2_self_intersecting(self):
        """Figure eight: both methods agree, and equal the grid winding-number integral."""
        for s in SYS:
            f8 = FourierLoop((2.5, 3.0), [[0, 0.5], [0, 0]], [[0.8, 0], [0, 0.4]])
            self.assertFalse(f8.is_simple())
            li, ai = line_integral(s, f8), area_integral(s, f8)
            self.assertLess(abs(li - ai), 1e-9)
            # independent brute force: sum xi * winding number on a grid
            poly = f8.d0(np.arange(500) / 500).T
            g1 = np.linspace(1.6, 3.4, 181)
            g2 = np.linspace(2.3, 3.7, 141)
            P1, P2 = np.meshgrid(g1, g2, indexing="ij")
            q = np.stack([P1.ravel(), P2.ravel()], axis=1)
            d = poly[None, :, :] - q[:, None, :]
            ang = np.arctan2(d[..., 1], d[..., 0])
            wind = np.round(np.sum(np.angle(np.exp(1j * (np.roll(ang, -1, axis=1) - ang))), axis=1) / (2 * math.pi))
            brute = float(np.sum(s.xi(q[:, 0], q[:, 1]) * wind) * (g1[1] - g1[0]) * (g2[1] - g2[0]))
            self.assertLess(abs(brute - ai), 0.05 * abs(ai) + 2e-4, (brute, ai))
            self.assertTrue(set(np.unique(wind)) <= {-1.0, 0.0, 1.0})
            self.assertIn(-1.0, wind)
            self.assertIn(1.0, wind)

    def test_case3_open_paths(self):
        for s in SYS:
            for _ in range(20):
                pts = RNG.uniform(1.0, 5.0, (4, 2))
                path = Composite([Line(pts[i], pts[i + 1]) for i in range(3)])
                self.assertLess(abs(line_integral(s, path) - open_path_phase(s, path)), 1e-9)
            arc = Composite([random_loop(), Line((0, 0), (0, 0))]).pieces[0]
            half = Composite([Line(arc.start, arc.start + (0.5, 0.2)), Line(arc.start + (0.5, 0.2), (2.0, 2.0))])
            self.assertLess(abs(line_integral(s, half) - open_path_phase(s, half)), 1e-9)

    def test_unicycle_area(self):
        u = UnicycleSystem()
        sq = polygon([(0, 0), (1, 0), (1, 2), (0, 2)])  # CCW, area 2
        self.assertAlmostEqual(line_integral(u, sq), -2.0, places=13)
        self.assertAlmostEqual(area_integral(u, sq), -2.0, places=13)


if __name__ == "__main__":
    unittest.main()
