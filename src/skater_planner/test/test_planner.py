"""The planner: smoothness, limits, knot density, methods, correction step, bad inputs."""

import math
import unittest

import numpy as np

from skater_planner.models import make_planner
from skater_planner.planner import PlanError, PlannerConfig
from skater_planner.systems import wrap_angle
from skater_planner.verify import integrate_script


class TestPlanner(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.p, cls.rig = make_planner("pinned")

    def check_script(self, plan, vmax, amax):
        sc = plan.script
        off = sc.offsets
        eps = 1e-9
        # C2 at every segment boundary: left and right limits of position, velocity, acceleration
        for t in off[1:-1]:
            l = [x[:, 0] for x in sc.eval(np.array([t - eps]))]
            r = [x[:, 0] for x in sc.eval(np.array([t + eps]))]
            for a, b, tol in zip(l, r, (1e-7, 1e-6, 1e-4)):
                self.assertLess(np.max(np.abs(a - b)), tol)
        for t in (0.0, sc.duration):
            _, v, a = sc.eval(np.array([t]))
            self.assertLess(np.max(np.abs(v)), 1e-12)
            self.assertLess(np.max(np.abs(a)), 1e-12)
        t = np.linspace(0, sc.duration, 200001)
        p, v, a = sc.eval(t)
        self.assertLessEqual(np.max(np.abs(v)), vmax * (1 + 1e-9))
        self.assertLessEqual(np.max(np.abs(a)), amax * (1 + 1e-6))
        # velocity really is the derivative of position, acceleration of velocity
        dt = t[1] - t[0]
        self.assertLess(np.max(np.abs(np.gradient(p[0], dt) - v[0])[1:-1]), 1e-3 * vmax)
        self.assertLess(np.max(np.abs(np.gradient(v[1], dt) - a[1])[1:-1]), 1e-2 * amax)
        return p

    def test_reorient_smooth_limits_and_target(self):
        cfg = self.p.config
        box = self.p.box
        for method in ("sinusoid", "max_phase"):
            plan = self.p.plan_reorient((2.0, 4.0, 0.3), -2.9, (4.5, 1.2), method=method)
            p = self.check_script(plan, cfg.max_velocity, cfg.max_acceleration)
            self.assertTrue(box.contains(p), method)
            fin = integrate_script(self.p.system, plan.script)
            self.assertLess(abs(wrap_angle(fin + 2.9)), 1e-8, method)
            self.assertLess(np.max(np.abs(plan.script.end - (4.5, 1.2))), 1e-12)
            self.assertGreaterEqual(plan.loop_count, 1)

    def test_max_phase_loops_run_warped_quicker_on_the_same_path(self):
        """The max-phase loops' time is redistributed along the path (curves.Warped,
        script.loop_speed_warp): within the limits, C2 across the turns, the same phase (the
        independent integrator) and points on the same loop, in less time than the uniform
        parameterisation."""
        from skater_planner.curves import Warped
        from skater_planner.script import time_segment

        fast, _ = make_planner("pinned", max_velocity=5.0, max_acceleration=60.0)
        for p in (self.p, fast):
            cfg = p.config
            for delta in (1.5707963, -0.7853982, 0.3):
                plan = p.plan_reorient((3.109, 3.109, 0.0), delta, method="max_phase")
                self.check_script(plan, cfg.max_velocity, cfg.max_acceleration)
                self.assertLess(abs(integrate_script(p.system, plan.script) - delta), 1e-8)
                seg = [s for s in plan.script.segments if s.kind == "loop"][0]
                self.assertIsInstance(seg.curve, Warped)
                loop, n = seg.curve.loop, seg.curve.turns
                self.assertEqual(n, plan.loop_count)
                uniform = time_segment(loop, cfg.max_velocity, cfg.max_acceleration, "loop")
                self.assertLess(seg.duration, uniform.duration, (delta, cfg.max_velocity))
                # every turn starts at the loop's start; the parameter only moves forward
                s = np.linspace(0.0, 1.0, 20001)
                u = seg.curve._u(s)[0]
                self.assertTrue(np.all(np.diff(u) > 0))
                seams = seg.curve.d0(np.arange(n + 1) / n)
                self.assertLess(np.max(np.abs(seams - loop.start[:, None])), 1e-12)
                # on the loop: each warped point is the loop's point at the warped parameter
                # (the closest of 20001 samples of the uniform loop is within their spacing)
                q = loop.d0(s)
                w = seg.curve.d0(s[::400])
                gap = np.min(np.linalg.norm(w[:, :, None] - q[:, None, :], axis=0), axis=1)
                self.assertLess(np.max(gap), 2 * loop.length() * n / s.size)

    def test_accelerate_scan_is_the_passes_round_the_loop(self):
        """script._accelerate (a min-plus scan) against the plain passes it replaces."""
        from skater_planner.script import _accelerate

        rng = np.random.default_rng(3)
        for m in (1, 2, 7, 50):
            v2, c = rng.uniform(0.0, 10.0, m), rng.uniform(0.0, 0.5, m)
            ref = v2.copy()
            for _ in range(3):  # three laps: nothing changes in the third
                for j in range(1, m + 1):
                    ref[j % m] = min(ref[j % m], ref[j - 1] + c[j - 1])
            np.testing.assert_allclose(_accelerate(v2, c), ref, rtol=0, atol=1e-12)

    def test_min_effort_method(self):
        plan = self.p.plan_reorient((3.0, 3.0, 0.0), 0.4, method="min_effort")
        self.check_script(plan, self.p.config.max_velocity, self.p.config.max_acceleration)
        fin = integrate_script(self.p.system, plan.script)
        self.assertLess(abs(wrap_angle(fin - 0.4)), 1e-8)

    def test_loop_direction_from_xi(self):
        """The loop turns CCW where sign(delta) = sign(xi) (systems.py convention)."""
        for method in ("sinusoid", "max_phase"):
            for target in (0.3, -0.3):
                plan = self.p.plan_reorient((3.0, 3.0, 0.0), target, method=method)
                loop = [s for s in plan.script.segments if s.kind == "loop"][0].curve
                q = loop.d0(np.linspace(0, 1, 2001))
                cross = q[0] * np.roll(q[1], -1) - np.roll(q[0], -1) * q[1]
                area = 0.5 * np.sum(cross)
                # xi at the enclosed region's centroid (the loop lies where xi has one sign)
                cx = np.sum((q[0] + np.roll(q[0], -1)) * cross) / (6 * area)
                cy = np.sum((q[1] + np.roll(q[1], -1)) * cross) / (6 * area)
                xi_c = self.p.system.xi(cx, cy)
                self.assertEqual(np.sign(area) * np.sign(xi_c), np.sign(target), method)

    def test_knots_reproduce_path_at_2500hz(self):
        plan = self.p.plan_reorient((1.5, 5.0, 0.0), 1.0, (2.0, 2.0))
        k = plan.knots(self.p.system)
        t = np.arange(0.0, plan.script.duration, 1.0 / 2500.0)
        exact = plan.script.eval(t)[0]
        for j in range(2):
            lin = np.interp(t, k["t"], k["pos"][:, j])
            self.assertLess(np.max(np.abs(lin - exact[j])), 1e-5)
        # predicted psi3 at the knots vs the independent integrator at the end
        self.assertLess(abs(k["psi3"][-1] - integrate_script(self.p.system, plan.script)), 1e-9)

    def test_move_drift_and_loops(self):
        plan = self.p.plan_move((1.0, 1.0, 0.5), (5.0, 4.0))
        fin = integrate_script(self.p.system, plan.script)
        self.assertLess(abs(fin - plan.predicted_final_psi3), 1e-9)
        self.assertGreater(abs(fin - 0.5), 1e-3)  # a real drift that step 1 must measure
        lp = self.p.plan_loops((3.0, 3.0, 0.0), 3, -0.1)
        self.assertEqual(lp.loop_count, 3)
        self.assertLess(abs(integrate_script(self.p.system, lp.script) + 0.3), 1e-9)

    def test_correction_step(self):
        plan = self.p.plan_reorient((2.0, 2.0, 0.0), 1.0)
        measured = (2.0, 2.0, 0.93)  # the run fell short (friction)
        corr = self.p.plan_correction(measured, 1.0)
        self.assertEqual(corr.method, "correction")
        self.assertLess(abs(integrate_script(self.p.system, corr.script) - 1.0), 1e-8)
        self.assertLess(corr.script.duration, plan.script.duration)

    def test_shorter_way_round_and_pi(self):
        for tgt in (math.pi, -math.pi, 3.0, -3.0):
            plan = self.p.plan_reorient((3.0, 3.0, 0.0), tgt)
            fin = integrate_script(self.p.system, plan.script)
            self.assertLessEqual(abs(fin), math.pi + 1e-6)
            self.assertLess(abs(wrap_angle(fin - tgt)), 1e-8)

    def test_bad_inputs(self):
        p = self.p
        cases = [
            (lambda: p.plan_reorient((math.nan, 3.0, 0.0), 1.0), "nan"),
            (lambda: p.plan_reorient((3.0, 3.0, 0.0), math.inf), "inf"),
            (lambda: p.plan_reorient((3.0, 3.0, 0.0), 1.0, (0.5, 3.0)), "0.5"),
            (lambda: p.plan_reorient((3.0, 3.0, 0.0), 1.0, (3.0, 5.36)), "5.32"),
            (lambda: p.plan_reorient((6.0, 3.0, 0.0), 1.0), "5.37"),
            (lambda: p.plan_reorient((3.0, 3.0, 0.0), 1.0, method="magic"), "magic"),
            (lambda: p.plan_loops((3.0, 3.0, 0.0), 2, 5.0), "5"),
        ]
        for f, needle in cases:
            with self.assertRaises(PlanError) as cm:
                f()
            self.assertIn(needle, str(cm.exception).lower())
        for kw, needle in (
            (dict(margin=3.0), "margin"),
            (dict(max_velocity=-1.0), "max_velocity"),
            (dict(max_velocity=100.0), "8"),
            (dict(max_acceleration=math.nan), "max_acceleration"),
        ):
            with self.assertRaises(PlanError) as cm:
                PlannerConfig.from_rig(self.rig, **kw)
            self.assertIn(needle, str(cm.exception))
        # a margin leaving a sliver: no loop fits, a clear error
        tight, _ = make_planner("pinned", margin=2.25)
        with self.assertRaises(PlanError) as cm:
            tight.plan_reorient((3.1, 3.1, 0.0), 1.0, (3.1, 3.1))
        self.assertIn("loop", str(cm.exception))


if __name__ == "__main__":
    unittest.main()
