#!/usr/bin/env python3
"""Satellite with two rotors (§5.1): kinematics vs the general model, Prop. 6 (phase = enclosed
spherical area, the three cases), the two-step planner over 1000 random start/target attitudes
(arcs and the minimum-effort circle), and bad inputs."""

import math
import os
import sys
import unittest

import numpy as np
import yaml

try:
    import skater_planner.spatial  # noqa: F401
except ImportError:  # source tree without a catkin build
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
from skater_planner.spatial import appb, so3
from skater_planner.spatial.model import Body, ThreeBodyModel
from skater_planner.spatial.satellite import RotorSatellite, polygon_segments, spherical_polygon_area, twist_about


def load(name):
    with open(appb.package_path("config", name), "r", encoding="utf-8") as f:
        return RotorSatellite.from_dict(yaml.safe_load(f))


def girard_area(verts):
    """Independent signed area of closed spherical polygons: fan triangles from the polygon's
    centroid direction, each by Girard's theorem (angle excess A + B + C - pi), signed by the
    orientation det(a, b, c)."""
    cen = verts.sum(1)
    cen /= np.linalg.norm(cen, axis=1, keepdims=True)
    tot = np.zeros(len(verts))
    V = verts.shape[1]
    for k in range(V):
        a, b, c = cen, verts[:, k], verts[:, (k + 1) % V]

        def ang(p, q, r):  # angle at p between arcs pq and pr
            t1 = q - (q * p).sum(1, keepdims=True) * p
            t2 = r - (r * p).sum(1, keepdims=True) * p
            return np.arctan2(np.linalg.norm(np.cross(t1, t2), axis=1), (t1 * t2).sum(1))

        E = ang(a, b, c) + ang(b, c, a) + ang(c, a, b) - math.pi
        tot += np.sign(np.einsum("ni,ni->n", a, np.cross(b, c))) * E
    return tot


def wrapdiff(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi)


class TestSatellite(unittest.TestCase):
    def setUp(self):
        self.rng = np.random.default_rng(5)
        self.sat = load("spatial_rotor_satellite.yaml")
        self.ortho = load("spatial_rotor_satellite_orthogonal.yaml")

    def test_kinematics_equal_general_model(self):
        """b1, b2 (with the minus sign the memo drops) = the three-body eq. 2.3 with d = r = 0."""
        s = self.sat
        bodies = (Body("r1", 1.0, s.Jr[0]), Body("sat", 10.0, s.J2), Body("r2", 1.0, s.Jr[1]))
        m = ThreeBodyModel.build("sat", bodies, [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0])
        for a1, a2 in ((0.3, -1.2), (2.0, 0.7)):
            S1, S3 = so3.rot(s.n[0], a1), so3.rot(s.n[1], a2)
            w_a = m.omega2(S1, S3, s.n[0] * 1.0, s.n[1] * 0.0)
            w_b = m.omega2(S1, S3, s.n[0] * 0.0, s.n[1] * 1.0)
            self.assertLess(np.abs(w_a - s.b1).max(), 1e-14)
            self.assertLess(np.abs(w_b - s.b2).max(), 1e-14)
        self.assertLess(float(s.b1 @ s.Jr[0] @ s.n[0]), 0)  # body turns against the rotor

    def _closed_polygons(self, N, V, spread):
        b0 = self.sat.b0
        R0 = so3.random_rotations(N, self.rng)
        p0 = R0 @ b0
        verts = [p0]
        for _ in range(V - 1):
            q = p0 + spread * self.rng.normal(size=(N, 3))
            verts.append(q / np.linalg.norm(q, axis=1, keepdims=True))
        return R0, np.stack(verts, 1)

    def test_phase_equals_area_random_polygons(self):
        """Prop. 6, Cases 1 and 2: the twist after a closed path = signed enclosed area, to 1e-9
        (random polygons self-intersect often); phase by integrating the rotor kinematics."""
        s = self.sat
        for V, spread in ((3, 0.4), (6, 0.5), (9, 0.9)):
            R0, verts = self._closed_polygons(200, V, spread)
            W, _ = polygon_segments(s.b0, R0, verts)
            T = np.ones(W.shape[:2])
            Rf = s.integrate(R0, W, np.zeros(W.shape[:2]), T)
            phase = twist_about(np.einsum("nji,njk->nik", R0, Rf), s.b0)
            area = girard_area(verts)
            self.assertLess(wrapdiff(phase, area).max(), 1e-9, (V, spread))
            self.assertLess(wrapdiff(spherical_polygon_area(verts), area).max(), 1e-9)

    def test_figure_eight_lobes_cancel(self):
        """Case 2: a figure eight with equal lobes traversed in opposite senses has zero phase;
        with unequal lobes, the difference of their areas."""
        s = self.sat
        e1, e2, b0 = s.e1, s.e2, s.b0
        for r_small in (0.3, 0.2):
            pts = []
            for sign, r in ((1, 0.3), (-1, r_small)):
                for t in np.linspace(0, 2 * math.pi, 40, endpoint=False):
                    x = sign * (r + r * -math.cos(t))
                    y = r * math.sin(t)
                    q = b0 + x * e1 + y * e2
                    pts.append(q / np.linalg.norm(q))
            verts = np.array(pts)[None]
            R0 = np.eye(3)[None]
            W, _ = polygon_segments(b0, R0, verts)
            Rf = s.integrate(R0, W, np.zeros(W.shape[:2]), np.ones(W.shape[:2]))
            phase = float(twist_about(Rf[0], b0))
            lobes = [girard_area(verts[:, :40]), girard_area(verts[:, 40:])]
            self.assertLess(abs(phase - float(lobes[0] + lobes[1])), 1e-9)
            self.assertLess(float(lobes[0] * lobes[1]), 0)  # opposite orientations
            if r_small == 0.3:
                self.assertLess(abs(phase), 1e-9)

    def test_open_path_closed_by_geodesic(self):
        """Case 3: the twist accumulated along an open path, measured in the frame carried back
        along the closing great circle, equals the area of the closed-up path; a great circle
        alone adds no twist."""
        s = self.sat
        R0, verts = self._closed_polygons(100, 5, 0.6)
        W_open, R_end = polygon_segments(s.b0, R0, verts)  # last arc is the closing geodesic
        # the closing arc alone is twist-free: it rotates about an axis perpendicular to b0
        self.assertLess(np.abs(W_open[:, -1] @ s.b0).max(), 1e-12)
        phase = twist_about(np.einsum("nji,njk->nik", R0, R_end), s.b0)
        self.assertLess(wrapdiff(phase, girard_area(verts)).max(), 1e-9)

    def _sweep(self, sat, method, N=1000):
        R0 = so3.random_rotations(N, self.rng)
        R1 = so3.random_rotations(N, self.rng)
        W, K, T, labels, tau = sat._plan_batch(R0, R1, method)
        Rf = sat.integrate(R0, W, K, T, steps=96)
        err = so3.geodesic_distance(Rf, R1)
        self.assertLess(float(err.max()), 1e-6, method)
        self.assertLess(so3.orthogonality_error(Rf), 1e-12)
        return W, K, T, tau

    def test_planner_1000_random_arcs(self):
        W, K, T, tau = self._sweep(self.sat, "arcs")
        self.assertTrue(np.all(np.abs(W @ self.sat.b0) < 1e-9))  # every arc twist-free

    def test_planner_1000_random_circle(self):
        self._sweep(self.sat, "circle")
        self._sweep(self.ortho, "circle", N=300)

    def test_single_plan_and_trajectory(self):
        s = self.sat
        R0, R1 = so3.random_rotations(2, self.rng)
        p = s.plan(R0, R1, "arcs")
        t = np.linspace(0, p.duration, 4001)
        th = s.angles(p, t)
        rates = s.rates(p, t)
        self.assertLess(np.abs(rates).max(), s.max_rate * (1 + 1e-9))
        # arcs have constant rotor rates: angles at the segment ends = sum of rate x duration
        edges = np.concatenate([[0.0], np.cumsum(p.T)])
        mids = 0.5 * (edges[1:] + edges[:-1])
        expect = np.cumsum(s.rates(p, mids) * p.T[:, None], 0)
        self.assertLess(np.abs(s.angles(p, edges[1:]) - expect).max(), 1e-9 * max(1, np.abs(th).max()))
        # and the body rate they command is b1 th1' + b2 th2' = the planned rate
        self.assertLess(np.abs(s.omega2(rates[:, 0], rates[:, 1]) @ s.b0).max(), 1e-12)

    def test_minimum_effort_circle_beats_arcs(self):
        """Identical orthogonal rotors: at equal duration the circle's effort is lower, for every
        twist, and close to the isoperimetric bound L^2 / T of the smallest enclosing circle."""
        s = self.ortho
        self.assertTrue(s.identical_orthogonal)
        for tw in (0.05, 0.5, 1.5, 3.0):
            R1 = so3.rot(s.b0, tw)
            pa, pc = s.plan(np.eye(3), R1, "arcs"), s.plan(np.eye(3), R1, "circle")
            self.assertAlmostEqual(pc.twist, tw, places=12)
            # rescale to unit total duration: effort ~ (rotor path length)^2 / T
            ea = s.effort(pa) * pa.duration
            ec = s.effort(pc) * pc.duration
            self.assertLess(ec, ea, tw)
            rho = math.acos(1 - tw / (2 * math.pi))
            L = 2 * math.pi * math.sin(rho) / np.linalg.norm(s.b1)
            self.assertAlmostEqual(ec, L * L, delta=1e-6 * L * L)

    def test_circle_is_locally_optimal(self):
        """Perturbing the circle's rate profile (keeping the same end attitude by re-solving the
        twist) never lowers the effort: the circle is a local optimum (§5.1.2)."""
        s = self.ortho
        tw = 1.0
        pc = s.plan(np.eye(3), so3.rot(s.b0, tw), "circle")
        base = s.effort(pc) * pc.duration
        # a family: ellipses on S^2 of the same enclosed area have longer perimeters
        for ecc in (0.9, 0.8, 1.2):
            n = 400
            t = np.linspace(0, 2 * math.pi, n, endpoint=False)
            rho = math.acos(1 - tw / (2 * math.pi))
            a = rho * ecc
            b = rho / ecc
            # scale so the polygon area equals the twist
            for _ in range(30):
                q = np.stack([np.sin(a) * np.cos(t) * 0 + np.tan(a) * np.cos(t), np.tan(b) * np.sin(t), np.ones(n)], 1)
                verts = q / np.linalg.norm(q, axis=1, keepdims=True)
                ar = float(spherical_polygon_area(verts[None])[0])
                f = math.sqrt(tw / ar)
                a, b = math.atan(math.tan(a) * f), math.atan(math.tan(b) * f)
            L = np.sum(np.arccos(np.clip(np.sum(verts * np.roll(verts, -1, 0), 1), -1, 1)))
            self.assertGreater((L / np.linalg.norm(s.b1)) ** 2, base * (1 + 1e-4))

    def test_bad_inputs_named(self):
        s = self.sat
        with self.assertRaisesRegex(so3.SpatialError, "R_target: not orthogonal"):
            s.plan(np.eye(3), np.eye(3) * 1.01, "arcs")
        with self.assertRaisesRegex(so3.SpatialError, "R_start: non-finite"):
            s.plan(np.full((3, 3), np.inf), np.eye(3), "arcs")
        with self.assertRaisesRegex(so3.SpatialError, "R_target: det = -1"):
            s.plan(np.eye(3), -np.eye(3), "arcs")
        with self.assertRaisesRegex(so3.SpatialError, "collinear"):
            RotorSatellite(np.eye(3), [np.diag([0.5, 0.3, 0.3])] * 2, [[1, 0, 0], [-2, 0, 1e-9]])
        with self.assertRaisesRegex(so3.SpatialError, "Assumption 1"):
            RotorSatellite(np.eye(3), [np.diag([0.5, 0.3, 0.4]), np.diag([0.3, 0.5, 0.3])], [[1, 0, 0], [0, 1, 0]])
        with self.assertRaisesRegex(so3.SpatialError, "method = 'spiral'"):
            s.plan(np.eye(3), np.eye(3), "spiral")


if __name__ == "__main__":
    unittest.main()
