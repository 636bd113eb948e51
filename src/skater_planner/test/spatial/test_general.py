#!/usr/bin/env python3
"""The general three-body planner (§5.2-5.3) on Example Satellite 1: 200 random start/target
configurations verified by integrating the full 3-D kinematics (eq. 2.3, momentum equation from
the 9x9 J, RKMK4) along the produced joint paths; joint limits on every sample; bad inputs."""

import os
import sys
import unittest

import numpy as np

try:
    import skater_planner.spatial  # noqa: F401
except ImportError:  # source tree without a catkin build
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
from skater_planner.spatial import appb, so3
from skater_planner.spatial.general import GeneralPlanner, random_configs, segment_shapes, stack_plans, verify_plans


class TestGeneral(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.model = appb.example_satellite_1()
        cls.planner = GeneralPlanner(cls.model)

    def _sweep(self, n, method, seed):
        rng = np.random.default_rng(seed)
        st = random_configs(self.model, n, rng)
        tg = random_configs(self.model, n, rng)
        plans = [
            self.planner.plan(st[0][i], st[1][i], st[2][i], tg[0][i], tg[1][i], tg[2][i], method=method)
            for i in range(n)
        ]
        res = verify_plans(self.model, st, plans)
        return plans, res

    def _check_limits(self, plans):
        P, v, c, _ = stack_plans(plans)
        lim = self.model.limits.max_angle
        worst = 0.0
        for s in np.linspace(0, 1, 17):
            S = segment_shapes(P, v, c, s)
            worst = max(worst, float(np.linalg.norm(so3.logm(S), axis=-1).max()))
        self.assertLessEqual(worst, lim + 1e-12)
        return worst

    def test_200_random_configurations_memo(self):
        plans, res = self._sweep(200, "memo", 21)
        self.assertLess(float(res["attitude"].max()), 1e-5)
        self.assertLess(float(res["shape"].max()), 1e-9)
        self.assertLess(max(p.predicted_error for p in plans), 1e-9)
        self.assertLess(so3.orthogonality_error(res["R2"]), 1e-12)
        worst = self._check_limits(plans)
        man = np.array([p.manoeuvres for p in plans])
        loops = np.array([p.loops for p in plans])
        eff = np.array([p.effort for p in plans])
        self.assertTrue(np.all(man <= 5))
        print(
            f"\n[memo, 200 plans] attitude err max {res['attitude'].max():.2e} rad, shape err max "
            f"{res['shape'].max():.2e} rad, manoeuvres {man.min()}-{man.max()} (mean {man.mean():.2f}),"
            f" loops mean {loops.mean():.1f} max {loops.max()}, effort median {np.median(eff):.1f} "
            f"rad^2/s, worst shoulder angle {worst:.3f} rad"
        )

    def test_euler_variant(self):
        plans, res = self._sweep(40, "euler", 22)
        self.assertLess(float(res["attitude"].max()), 1e-5)
        self.assertLess(float(res["shape"].max()), 1e-9)
        self._check_limits(plans)
        self.assertTrue(all(p.manoeuvres <= 3 for p in plans))

    def test_step3_with_issue3_planner(self):
        """planar='issue3': steps 3-4 use the smooth timed scripts of the planar planner (issue 3)
        for the planar restrictions; the independent 3-D integration still lands on the target."""
        pl = GeneralPlanner(self.model, planar="issue3")  # the planar planner is in the workspace
        rng = np.random.default_rng(31)
        st, tg = random_configs(self.model, 2, rng), random_configs(self.model, 2, rng)
        plans = [pl.plan(*(a[i] for a in st), *(a[i] for a in tg), method="euler") for i in range(2)]
        res = verify_plans(self.model, st, plans)
        self.assertLess(float(res["attitude"].max()), 1e-5)
        self.assertLess(float(res["shape"].max()), 1e-9)
        self.assertTrue(all(p.method == "euler+issue3" for p in plans))
        self._check_limits_segments(plans)

    def _check_limits_segments(self, plans):
        lim = self.model.limits.max_angle
        for p in plans:
            for sg in p.segments:
                S, _ = sg.shapes_rates(np.linspace(0, 1, 33))
                self.assertLessEqual(float(np.linalg.norm(so3.logm(S), axis=-1).max()), lim + 1e-12)

    def test_sampled_trajectory_reaches_target(self):
        """sample_plan (Magnus-4 between samples, used by the CLI and rviz) ends on the target."""
        from skater_planner.spatial.general import sample_plan

        rng = np.random.default_rng(9)
        st, tg = random_configs(self.model, 1, rng), random_configs(self.model, 1, rng)
        p = self.planner.plan(*(a[0] for a in st), *(a[0] for a in tg), method="euler")
        t, S1, S3, R2 = sample_plan(self.model, p, st[0][0], dt=0.5)
        self.assertAlmostEqual(float(t[-1]), p.duration, places=9)
        self.assertLess(float(so3.geodesic_distance(R2[-1], tg[0][0])), 1e-6)
        self.assertLess(float(so3.geodesic_distance(S1[-1], tg[1][0])), 1e-12)

    def test_decompositions_recompose(self):
        rng = np.random.default_rng(3)
        pl = self.planner
        for X in so3.random_rotations(50, rng):
            for method in ("memo", "euler"):
                Y = np.eye(3)
                for axis, ang, _, _ in pl.decompose(X, method):
                    Y = Y @ so3.rot(pl.nA if axis == "A" else pl.nB, ang)
                self.assertLess(float(so3.geodesic_distance(Y, X)), 1e-12, method)

    def test_memo_singular_beta_one_manoeuvre(self):
        """Issue 16: X = Rot(nB, +-pi/2) (X b0 = +-nA, beta = +-pi/2, alpha undefined) is one
        manoeuvre, not alpha-from-rounding-noise plus the three twist arcs undoing it; a twist
        at the singularity merges into alpha (Rot(nB, pi/2) Rot(b0, t) = Rot(nA, t) Rot(nB, pi/2))."""
        pl = self.planner
        rng = np.random.default_rng(16)
        I = np.eye(3)
        for sign in (1.0, -1.0):
            X = so3.rot(pl.nB, sign * np.pi / 2)
            for R0 in so3.random_rotations(4, rng):  # R0^T (R0 X) carries rounding noise
                p = pl.plan(R0, I, I, R0 @ X, I, I, method="memo")
                self.assertEqual(p.manoeuvres, 1)
                self.assertLess(p.predicted_error, 1e-12)
                res = verify_plans(self.model, (R0[None], I[None], I[None]), [p])
                self.assertLess(float(res["attitude"][0]), 1e-6)
            noisy = X @ so3.rot(rng.normal(size=3), 1e-15)
            out = pl.decompose(noisy, "memo")
            self.assertEqual([(a, round(x, 12)) for a, x, _, _ in out], [("B", round(sign * np.pi / 2, 12))])
            a, t = 0.3, 0.2  # genuine alpha and twist at beta = pi/2: two manoeuvres, step 4 dropped
            X2 = so3.rot(pl.nA, a) @ so3.rot(pl.nB, sign * np.pi / 2) @ so3.rot(pl.b0, t)
            out = pl.decompose(X2, "memo")
            self.assertEqual([m[0] for m in out], ["A", "B"])
            Y = so3.rot(pl.nA, out[0][1]) @ so3.rot(pl.nB, out[1][1])
            self.assertLess(float(so3.geodesic_distance(Y, X2)), pl.SNAP_TOL)
        # away from the singularity the twist is kept (5 manoeuvres)
        X3 = so3.rot(pl.nA, 0.3) @ so3.rot(pl.nB, 1.0) @ so3.rot(pl.b0, 0.2)
        self.assertEqual(len(pl.decompose(X3, "memo")), 5)

    def test_planar_sign_in_3d(self):
        """A planar manoeuvre about nA turns the 3-D body by +phi about nA (body frame)."""
        pl = self.planner
        segs, man = pl._manoeuvre("A", 0.4, 3, "t")
        from skater_planner.spatial.general import GeneralPlan

        plan = GeneralPlan(segs, np.eye(3), 0.0, 1, man.n_loops, 0.0, "t", (so3.rot(pl.nA, 0.4), np.eye(3), np.eye(3)))
        I = np.eye(3)[None]
        res = verify_plans(self.model, (I, I, I), [plan])
        self.assertLess(float(res["attitude"][0]), 1e-7)

    def test_bad_inputs_named(self):
        pl = self.planner
        I = np.eye(3)
        far = so3.rot(np.array([0, 0, 1.0]), 2.5)
        with self.assertRaisesRegex(so3.SpatialError, "S1_target: shoulder rotation 2.5 rad exceeds"):
            pl.plan(I, I, I, I, far, I)
        with self.assertRaisesRegex(so3.SpatialError, "R2_target: not orthogonal"):
            pl.plan(I, I, I, 2 * I, I, I)
        with self.assertRaisesRegex(so3.SpatialError, "S3_start: non-finite"):
            pl.plan(I, I, np.full((3, 3), np.nan), I, I, I)
        with self.assertRaisesRegex(so3.SpatialError, "method = 'x'"):
            pl.plan(I, I, I, so3.rot(np.array([1.0, 0, 0]), 0.3), I, I, method="x")


if __name__ == "__main__":
    unittest.main()
