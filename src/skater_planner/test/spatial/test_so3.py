#!/usr/bin/env python3
"""SO(3) toolkit: exp/log, validation errors, and the Lie-group integrators against a closed form
(a body rate turning about b0 at constant speed) and by orthogonality."""

import math
import os
import sys
import unittest

import numpy as np

try:
    import skater_planner.spatial  # noqa: F401
except ImportError:  # source tree without a catkin build
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
from skater_planner.spatial import so3


def closed_form(R0, w0, b0, kappa, t):
    """w(t) = Rot(b0, kappa t) w0  =>  R(t) = R0 exp(t (w0 + kappa b0)) Rot(b0, -kappa t)."""
    return R0 @ so3.expm(t * (w0 + kappa * b0)) @ so3.rot(b0, -kappa * t)


class TestSO3(unittest.TestCase):
    def setUp(self):
        self.rng = np.random.default_rng(7)

    def test_exp_log_roundtrip(self):
        R = so3.random_rotations(2000, self.rng)
        w = so3.logm(R)
        self.assertLess(np.abs(so3.expm(w) - R).max(), 1e-12)
        self.assertTrue(np.all(np.linalg.norm(w, axis=1) <= math.pi + 1e-12))
        # near pi and near 0
        ax = np.array([0.3, -0.4, 0.866])
        ax /= np.linalg.norm(ax)
        for a in (math.pi, math.pi - 1e-9, 1e-9, 0.0):
            Ra = so3.rot(ax, a)
            self.assertLess(np.abs(so3.expm(so3.logm(Ra)) - Ra).max(), 1e-9, a)

    def test_geodesic_distance(self):
        ax = np.array([1.0, 2.0, 2.0]) / 3.0
        for a in (1e-9, 0.3, 2.0, 3.1):
            self.assertAlmostEqual(float(so3.geodesic_distance(np.eye(3), so3.rot(ax, a))), a, places=12)

    def test_rkmk4_against_closed_form(self):
        b0 = np.array([0.0, 0.0, 1.0])
        R0 = so3.random_rotations(1, self.rng)[0]
        w0, kappa = np.array([1.3, -0.4, 0.0]), 2.1
        f = lambda t, R: so3.rot(b0, kappa * t) @ w0  # noqa: E731
        errs = []
        for n in (50, 100):
            R = so3.integrate_body(R0, f, 0.0, 3.0, n)
            errs.append(float(so3.geodesic_distance(R, closed_form(R0, w0, b0, kappa, 3.0))))
        self.assertLess(errs[1], 1e-7)
        self.assertGreater(errs[0] / errs[1], 12.0)  # fourth order: ratio ~16
        self.assertLess(errs[0] / errs[1], 20.0)

    def test_magnus4_against_closed_form(self):
        b0 = np.array([0.0, 0.6, 0.8])
        w0 = np.cross(b0, [1.0, 0.0, 0.0])
        R0 = np.eye(3)
        for n, tol in ((200, 1e-9),):
            nodes = so3.magnus4_nodes(0.0, 2.0, n)
            w = np.einsum("nij,j->ni", so3.rot(np.broadcast_to(b0, (len(nodes), 3)), 1.7 * nodes), w0)
            R = so3.magnus4(R0, w, 0.0, 2.0)
            self.assertLess(float(so3.geodesic_distance(R, closed_form(R0, w0, b0, 1.7, 2.0))), tol)

    def test_orthogonality_kept(self):
        R0 = so3.random_rotations(8, self.rng)
        w = self.rng.normal(size=(8, 3)) * 3
        f = lambda t, R: w * np.cos(t)[..., None] + np.cross(w, R[..., 0])  # noqa: E731
        R = so3.integrate_body(R0, f, 0.0, 20.0, 4000)
        self.assertLess(so3.orthogonality_error(R), 1e-12)
        self.assertTrue(np.all(np.linalg.det(R) > 0))

    def test_bad_rotations_named(self):
        with self.assertRaisesRegex(so3.SpatialError, "R_target: not orthogonal"):
            so3.check_rotation(np.diag([1.0, 1.0, 1.001]), "R_target")
        with self.assertRaisesRegex(so3.SpatialError, "non-finite"):
            so3.check_rotation(np.diag([1.0, np.nan, 1.0]), "R_start")
        with self.assertRaisesRegex(so3.SpatialError, "reflection"):
            so3.check_rotation(np.diag([1.0, 1.0, -1.0]), "R")
        with self.assertRaisesRegex(so3.SpatialError, r"shape \(2, 2\)"):
            so3.check_rotation(np.eye(2), "R")


if __name__ == "__main__":
    unittest.main()
