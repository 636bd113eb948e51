"""The unicycle (memo sec. 2.4 / 3.4) through the same machinery: parallel parking by a square
(Fig. 3.4) and by a circle, delta y = the enclosed area (xi = -1 constant, clockwise = +)."""

import unittest

import numpy as np

from skater_planner.systems import UnicycleSystem
from skater_planner.unicycle import parallel_park
from skater_planner.verify import integrate_script


class TestUnicycle(unittest.TestCase):
    def test_xi_constant(self):
        u = UnicycleSystem()
        P = np.random.default_rng(0).uniform(-2, 2, (2, 100))
        np.testing.assert_allclose(u.xi(*P), -1.0)
        np.testing.assert_allclose(u.xi_fd(*P), -1.0, atol=1e-8)
        n = UnicycleSystem(linear=False)
        np.testing.assert_allclose(n.xi(*P * 0.3), n.xi_fd(*P * 0.3), atol=1e-7)

    def test_parallel_park_square_and_circle(self):
        u = UnicycleSystem()
        for shape in ("square", "circle"):
            for dy in (0.5, -0.25):
                sc, li, ai = parallel_park(dy, shape)
                self.assertAlmostEqual(li, dy, places=12)
                self.assertAlmostEqual(ai, dy, places=12)
                self.assertLess(abs(integrate_script(u, sc) - dy), 1e-9)
                self.assertLess(np.max(np.abs(sc.end - sc.start)), 1e-12)  # back to the same shape

    def test_nonlinear_unicycle_same_machinery(self):
        sc, li, ai = parallel_park(0.1, "circle", linear=False)
        self.assertLess(abs(li - ai), 1e-9)
        self.assertLess(abs(integrate_script(UnicycleSystem(False), sc) - li), 1e-9)


if __name__ == "__main__":
    unittest.main()
