#!/usr/bin/env python3
"""General three-body model (Prop. 1, §2.2-2.3, App. A/B).

Independent check: kinetic energy and angular momentum of the three bodies computed from their
centres of mass (positions differentiated by central finite differences along R_i exp(t w_i))
and their own inertia tensors, with the system centre of mass held fixed (zero linear momentum)
-- none of the M_ij/K_ij algebra is used.
"""

import os
import sys
import unittest

import numpy as np

try:
    import skater_planner.spatial  # noqa: F401
except ImportError:  # source tree without a catkin build
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
from skater_planner.spatial import appb, so3
from skater_planner.spatial.model import Body, ThreeBodyModel, model_from_dict
from skater_planner.spatial.planar import planar_coefficients


def random_model(rng):
    """Bodies with full (non-diagonal) inertia tensors and arbitrary offsets."""
    bodies = []
    for name in ("a", "b", "c"):
        Q = so3.random_rotations(1, rng)[0]
        d = rng.uniform(0.5, 2.0, 3)
        d = np.sort(d)
        d[2] = min(d[2], d[0] + d[1])  # triangle inequality
        bodies.append(Body(name, float(rng.uniform(5, 50)), Q @ np.diag(d) @ Q.T))
    v = rng.normal(size=(4, 3))
    return ThreeBodyModel.build("random", tuple(bodies), v[0], v[1], v[2], v[3])


class Independent:
    """Positions/velocities of the three centres of mass, from first principles."""

    def __init__(self, m):
        self.m = m
        self.mass = np.array([b.mass for b in m.bodies])

    def coms(self, R1, R2, R3):
        m = self.m
        x1 = R2 @ m.r1 + R1 @ m.d1  # relative to body 2's centre of mass c
        x3 = R2 @ m.r3 + R3 @ m.d3
        rel = np.stack([x1, np.zeros(3), x3])
        c = -(self.mass @ rel) / self.mass.sum()  # system centre of mass at the origin
        return rel + c

    def energy_momentum(self, R, w, h=1e-6):
        X = lambda t: self.coms(*[R[i] @ so3.expm(t * w[i]) for i in range(3)])  # noqa: E731
        x = X(0.0)
        xd = (X(h) - X(-h)) / (2 * h)
        T = 0.5 * float(np.sum(self.mass * np.sum(xd * xd, 1)))
        L = np.sum(self.mass[:, None] * np.cross(x, xd), 0)
        for i in range(3):
            Ji = self.m.bodies[i].inertia
            T += 0.5 * w[i] @ Ji @ w[i]
            L += R[i] @ Ji @ w[i]
        return T, L


class TestModel(unittest.TestCase):
    def setUp(self):
        self.rng = np.random.default_rng(11)
        self.sat = appb.example_satellite_1()

    def test_kinetic_energy_matches_independent(self):
        for m in (self.sat, random_model(self.rng), random_model(self.rng)):
            ind = Independent(m)
            for _ in range(5):
                R = so3.random_rotations(3, self.rng)
                w = self.rng.normal(size=(3, 3))
                S1, S3 = R[1].T @ R[0], R[1].T @ R[2]
                T_model = float(m.kinetic_energy(S1, S3, w[0], w[1], w[2]))
                T_ind, _ = ind.energy_momentum(R, w)
                self.assertAlmostEqual(T_model, T_ind, delta=1e-7 * max(1.0, T_ind))

    def test_zero_momentum_kinematics(self):
        """w from eq. 2.3 (frames included) gives zero angular momentum, computed independently."""
        for m in (self.sat, random_model(self.rng)):
            ind = Independent(m)
            for _ in range(5):
                R2 = so3.random_rotations(1, self.rng)[0]
                S1, S3 = so3.random_rotations(2, self.rng)
                u1, u2 = self.rng.normal(size=(2, 3))
                w1, w2, w3 = m.omegas(S1, S3, u1, u2)
                R = [R2 @ S1, R2, R2 @ S3]
                _, L = ind.energy_momentum(R, [w1, w2, w3])
                scale = max(1.0, float(np.abs(m.momentum_terms(S1, S3)[0]).max() * np.abs(u1).max()))
                self.assertLess(np.abs(L).max(), 1e-7 * scale)
                # the momentum map of the model agrees (spatial = R2 h)
                h = m.momentum_body2(S1, S3, w1, w2, w3)
                self.assertLess(np.abs(R2 @ h).max(), 1e-10 * scale)
                # and with a nonzero w2 added it measures the independent momentum
                w_extra = self.rng.normal(size=3)
                ww = [S1.T @ w_extra + w1, w_extra + w2, S3.T @ w_extra + w3]
                _, L2 = ind.energy_momentum(R, ww)
                self.assertLess(np.abs(R2 @ m.momentum_body2(S1, S3, *ww) - L2).max(), 1e-6 * max(1, np.abs(L2).max()))

    def test_memo_omits_frames(self):
        """The memo's A_i without the R_2j frames gives nonzero momentum away from home."""
        m = self.sat
        S1, S3 = so3.rot(np.array([0, 0, 1.0]), 1.0), so3.rot(np.array([0, 1.0, 0]), -0.7)
        J11, J22, J33, J12, J13, J23 = m.blocks(S1, S3)
        A1 = J11 + J12.T + J13.T  # memo: column sums without frames
        A2, A3 = J12 + J22 + J23.T, J13 + J23 + J33
        u1 = np.array([0.0, 0.3, 1.0])
        w2 = -np.linalg.solve(A1 + A2 + A3, A1 @ u1)
        w1, w3 = w2 + u1, w2  # memo's phi coordinates
        R = [S1, np.eye(3), S3]
        _, L = Independent(m).energy_momentum(R, [S1.T @ w2 + u1, w2, S3.T @ w2])
        self.assertGreater(np.abs(L).max(), 1e-2)
        del w1, w3

    def test_appb_comparison(self):
        """Computed from the stated geometry vs the memo's printed matrices (doc/spatial.md)."""
        rows = {r[0]: r for r in appb.comparison()}
        agree = [
            "eps12 = eps23 [kg]",
            "eps13 [kg]",
            "J22 (body inertia) [kg m^2]",
            "M22 [kg m^2]",
            "M12 [m]",
            "M13 = -M12 [m]",
            "K12 [kg m]",
            "K13 [kg m]",
        ]
        for k in agree:
            self.assertLess(rows[k][3], 0.2, k)
        # the differences the doc explains, with their explanations checked numerically
        m = self.sat
        arm = m.bodies[0]
        about_end = arm.inertia[1, 1] + arm.mass * 0.5**2
        memo = appb.memo_printed()
        self.assertAlmostEqual(about_end, memo["J11"][1, 1], delta=0.05)  # 13.49 vs 13.5
        self.assertAlmostEqual(memo["M11"][1, 1] - m.M["11"][1, 1], arm.mass * 0.5**2, delta=0.05)
        self.assertAlmostEqual(abs(memo["K23"][1, 2]), abs(m.eps23 * 0.5 + m.eps13 * -1.0), delta=0.1)
        self.assertAlmostEqual(abs(m.K["23"][1, 2]) * abs(m.M["23"][1, 2]), 10.0, places=9)
        self.assertGreater(rows["J23 block at home [kg m^2]"][3], 8.0)

    def test_planar_restriction(self):
        """About nA, nB the 3-D kinematics reduce to Prop. 2 with k_ij from the bodies."""
        m = self.sat
        nA, nB = m.planar_axes()
        self.assertAlmostEqual(float(np.cross(nA, nB) @ m.b0), 1.0, places=12)
        for n in (nA, nB):
            k = planar_coefficients(m.planar_k(n))
            p = self.rng.uniform(-2, 2, size=(50, 2))
            u = self.rng.normal(size=(50, 2))
            w2 = m.omega2(so3.rot(n, p[:, 0]), so3.rot(n, p[:, 1]), u[:, :1] * n, u[:, 1:] * n)
            b1, b2 = k.b(p[:, 0], p[:, 1])
            self.assertLess(np.abs(w2 - (b1 * u[:, 0] + b2 * u[:, 1])[:, None] * n).max(), 1e-12)
        # the planar k_ij equal the free-floating formulas of skater_description (doc/model.md)
        kz = m.planar_k(nA)
        e12, e13 = m.eps12, m.eps13
        self.assertAlmostEqual(kz["k12"], m.d1 @ (e12 * m.r1 + e13 * m.z), places=10)
        self.assertAlmostEqual(kz["k13"], -e13 * m.d1 @ m.d3, places=10)
        # a generic axis perpendicular to b0 is NOT an exact planar restriction (body not
        # axisymmetric about b0): the error is named
        with self.assertRaisesRegex(so3.SpatialError, "not planar in 3-D"):
            m.check_planar_axis(np.array([0.0, 0.6, 0.8]))

    def test_bad_inputs_named(self):
        good = {
            "bodies": {
                "arm1": {"mass": 1.0, "inertia": [1, 1, 1]},
                "body": {"mass": 2.0, "inertia": [1, 1, 1]},
                "arm2": {"mass": 1.0, "inertia": [1, 1, 1]},
            },
            "joints": {"r1": [-1, 0, 0], "r3": [1, 0, 0], "d1": [-1, 0, 0], "d3": [1, 0, 0]},
        }
        model_from_dict(good)
        import copy

        bad = copy.deepcopy(good)
        bad["bodies"]["arm1"]["mass"] = -1.0
        with self.assertRaisesRegex(so3.SpatialError, r"bodies.arm1.mass = -1.0"):
            model_from_dict(bad)
        bad = copy.deepcopy(good)
        bad["joints"]["d1"] = [float("nan"), 0, 0]
        with self.assertRaisesRegex(so3.SpatialError, "joints.d1: non-finite"):
            model_from_dict(bad)
        bad = copy.deepcopy(good)
        bad["bodies"]["body"]["inertia"] = [1, 1, 5]
        with self.assertRaisesRegex(so3.SpatialError, "triangle inequality"):
            model_from_dict(bad)
        bad = copy.deepcopy(good)
        bad["limits"] = {"shoulder_max_angle": 4.0}
        with self.assertRaisesRegex(so3.SpatialError, r"shoulder_max_angle = 4.0"):
            model_from_dict(bad)

    def test_singular_V_named(self):
        """A locked inertia that is not invertible is reported (V of §2.3 does not exist)."""
        m = self.sat
        object.__setattr__(m, "M", dict(m.M))
        m.M["11"] = m.M["11"] * 0
        m.M["22"] = np.zeros((3, 3))
        m.M["33"] = np.zeros((3, 3))
        object.__setattr__(m, "K", {k: v * 0 for k, v in m.K.items()})
        with self.assertRaisesRegex(so3.SpatialError, "singular"):
            m.V(np.eye(3), np.eye(3))


if __name__ == "__main__":
    unittest.main()
