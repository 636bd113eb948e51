#!/usr/bin/env python3
"""Time-optimal reorientation (issue 16 part 4): the motor model is the simulator's, the inverse
dynamics agree with finite differences of the full Lagrangian and with the energy balance, and
the +90 deg plan keeps every limit at fine resolution, reaches the phase under an independent
integration (psi3' from the angular momentum, not from b), is faster than the TOPP-timed
max-phase and sinusoid scripts, and is the fastest of the loop counts it compared.  Needs casadi
(scripts/pydeps.sh); skipped, saying so, where it cannot be imported."""

import math
import os
import unittest

import numpy as np
import yaml

from skater_planner.models import make_planner
from skater_planner.planner import PlanError
from skater_planner.sim_check import find_sim_prescribed, lagrangian_torques, mass_q, plan_state, psi3_rate

try:
    import casadi  # noqa: F401
except ImportError:  # pragma: no cover
    casadi = None
else:
    from skater_planner import time_optimal as to

HERE = os.path.dirname(os.path.abspath(__file__))
DRIVER_YAML = os.path.join(HERE, "..", "..", "skater_driver", "config", "driver.yaml")
GL_X, GL_W = np.polynomial.legendre.leggauss(8)
GL_X, GL_W = 0.5 * (GL_X + 1.0), 0.5 * GL_W


def interval_nodes(script):
    """Node times of the plan's piecewise-quadratic segment (its acceleration jumps)."""
    seg = script.segments[-1]
    return script.offsets[-2] + seg.curve.t * (seg.duration / seg.curve.T)


def gauss_times(nodes):
    h = np.diff(nodes)
    return (nodes[:-1, None] + h[:, None] * GL_X[None, :]).ravel(), (h[:, None] * GL_W[None, :]).ravel()


@unittest.skipIf(casadi is None, "casadi not importable: run scripts/pydeps.sh")
class TestTimeOptimal(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.p, cls.rig = make_planner("pinned")
        cls.lim = to.ActuatorLimits.from_rig(cls.rig)
        cls.tp = to.TimeOptimalPlanner(cls.p, cls.lim)
        cls.c = cls.p.box.centre
        cls.delta = math.pi / 2
        cls.res = cls.tp.plan(cls.c, cls.c, cls.delta)
        cls.k = cls.p.system.k

    # -- the motor model -------------------------------------------------------------------------
    def test_motor_model_is_the_simulators_and_the_drivers(self):
        m = to.MotorModel()
        with open(DRIVER_YAML, encoding="utf-8") as f:
            drv = yaml.safe_load(f)["motor"]
        for key, v in drv.items():
            self.assertEqual(getattr(m, key), v, key)
        exe = find_sim_prescribed()
        if exe is None:
            self.skipTest("sim_prescribed (skater_sim) not built: the driver's values were checked")
        import subprocess

        from skater_planner.models import default_urdf

        out = subprocess.run(
            [exe, default_urdf(), "rig", "0"],
            input="0 3 3 0 0\n0.001 3 3 0 0\n",
            capture_output=True,
            text=True,
            timeout=60,
        )
        vals = {
            ln[1:].split()[0]: float(ln[1:].split()[1]) for ln in out.stdout.splitlines() if ln.startswith("# motor/")
        }
        self.assertEqual(to.MotorModel.from_params(vals), m)
        self.assertEqual(set(vals) - {"motor/rotor_inertia"}, {"motor/" + k for k in to.MotorModel.KEYS})
        # the 24 V supply below the amplified DAC's largest set-point (DBC: 2047 counts of 10/2048 V)
        self.assertEqual(m.max_voltage, min(vals["motor/supply_voltage"], vals["motor/amp_gain"] * 10.0 * 2047 / 2048))

    def test_torque_bounds_are_the_winding_equation(self):
        # physics.cpp Physics::forces: tau = K_t / R (V - K_e omega); at the bounds |V| = V_max
        m = to.MotorModel()
        w = np.linspace(-8.0, 8.0, 17)
        lo, hi = m.torque_bounds(w)
        np.testing.assert_allclose(m.voltage(hi, w), m.max_voltage, rtol=1e-14)
        np.testing.assert_allclose(m.voltage(lo, w), -m.max_voltage, rtol=1e-14)
        self.assertTrue(np.all(np.diff(hi) < 0))  # back-EMF: less torque the faster it turns
        lo_e, hi_e = m.torque_bounds(w, effort=0.3)
        self.assertTrue(np.all(hi_e <= 0.3) and np.all(lo_e >= -0.3))

    # -- inverse dynamics ---------------------------------------------------------------------
    def test_inverse_dynamics_against_the_full_lagrangian(self):
        rng = np.random.default_rng(4)
        for mode, jr in (("pinned", 0.0), ("pinned", 2.4e-6), ("free", 0.0)):
            p, _ = make_planner(mode)
            k = p.system.k.with_rotors(jr)
            dyn = to.ArmDynamics(p.system.k, rotor_inertia=jr)
            c, A = rng.uniform(2.0, 4.0, 2), rng.uniform(0.3, 1.0, 2)
            w, ph = rng.uniform(2.0, 9.0, 2), rng.uniform(0, 2 * np.pi, 2)

            def arms(t):
                t = np.atleast_1d(t)
                arg = w[:, None] * t[None, :] + ph[:, None]
                return (
                    c[:, None] + A[:, None] * np.sin(arg),
                    (A * w)[:, None] * np.cos(arg),
                    -(A * w * w)[:, None] * np.sin(arg),
                )

            def state(t):
                q, v, _ = arms(t)
                return np.vstack([np.zeros(q.shape[1]), q]), np.vstack([psi3_rate(k, q, v), v])

            t = np.linspace(0.0, 2.0, 301)
            fd = lagrangian_torques(k, state, t)
            mine = dyn.tau(*arms(t))
            # finite differences: O(dt^2 |p'''|) ~ 1e-9 N m (dt = 1e-5 s), round-off ~1e-12
            self.assertLess(np.max(np.abs(fd[1:] - mine)), 1e-6, mode)
            self.assertLess(np.max(np.abs(fd[0])), 1e-6, mode)  # the free joint needs no torque
            self.assertGreater(np.max(np.abs(mine)), 0.01, mode)  # a real test: torques of the order of the motors'

    def test_energy_balance_along_the_plan(self):
        # work done by the arm torques = the kinetic energy of the whole skater (psi3' from zero momentum)
        sc = self.res.script
        nodes = interval_nodes(sc)
        t1 = nodes[len(nodes) // 3]
        tg, wg = gauss_times(nodes[nodes <= t1])
        p, v, a = sc.eval(tg)
        work = float(np.sum(wg * np.sum(self.tp.dyn.tau(p, v, a) * v, axis=0)))
        p1, v1, _ = sc.eval(np.array([t1]))
        qd = np.r_[psi3_rate(self.k, p1, v1), v1[:, 0]]
        kinetic = 0.5 * qd @ mass_q(self.k, p1[0], p1[1])[0] @ qd
        self.assertGreater(kinetic, 0.01)
        self.assertAlmostEqual(work, kinetic, delta=1e-9 * kinetic)

    # -- the plan -------------------------------------------------------------------------------
    def test_limits_at_fine_resolution(self):
        sc, lim = self.res.script, self.lim
        rep = to.check_limits(sc, self.tp.dyn, lim, self.p.box)
        self.assertTrue(rep.within(), rep)
        self.assertGreater(rep.samples, 20 * sc.duration / 0.01)
        self.assertGreater(rep.voltage, 0.999)  # time-optimal: it does use the motors' voltage
        # independent torques (finite differences of the Lagrangian) at each interval's middle and
        # 5e-5 s inside both ends (the acceleration jumps there)
        nodes = interval_nodes(sc)
        t = np.concatenate([0.5 * (nodes[:-1] + nodes[1:]), nodes[:-1] + 5e-5, nodes[1:] - 5e-5])
        tau = lagrangian_torques(self.k, plan_state(self.k, sc), t)[1:]
        _, v, _ = sc.eval(t)
        m = lim.motor
        fd_err = 1e-6  # N m, the bound test_inverse_dynamics_against_the_full_lagrangian asserts
        self.assertLessEqual(np.max(np.abs(m.voltage(tau, v))), lim.voltage + m.resistance * fd_err / m.torque_constant)
        self.assertLessEqual(np.max(np.abs(tau)), min(lim.effort) + fd_err)
        self.assertLessEqual(np.max(np.abs(v)), min(lim.velocity))
        # the box: every quadratic's extremum inside the margin box; at rest at the start shape
        lo, hi = sc.segments[-1].curve.bounds()
        self.assertTrue(np.all(lo >= np.asarray(self.p.box.lower)) and np.all(hi <= np.asarray(self.p.box.upper)))
        for tt in (0.0, sc.duration):
            pos, vel, _ = sc.eval(np.array([tt]))
            np.testing.assert_allclose(pos[:, 0], self.c, atol=1e-12)
            self.assertLess(np.max(np.abs(vel)), 1e-12)

    def test_reaches_the_phase_in_the_model(self):
        # psi3 by integrating psi3' = -(Mq_01 psi1' + Mq_02 psi2') / Mq_00 (the momentum about the
        # pivot is zero) over every interval, not the planner's b . psi'
        sc = self.res.script
        tg, wg = gauss_times(interval_nodes(sc))
        p, v, _ = sc.eval(tg)
        dpsi3 = float(np.sum(wg * psi3_rate(self.k, p, v)))
        self.assertLess(abs(dpsi3 - self.delta), 1e-8)
        self.assertLess(abs(sc.predicted_final_psi3 - self.delta), 1e-9)

    def test_faster_than_the_time_scaled_loops_and_the_fastest_count(self):
        T = self.res.script.duration
        for method in ("max_phase", "sinusoid"):
            geo, base = self.tp.baseline(self.c, self.c, self.delta, method=method)
            rep = to.check_limits(base, self.tp.dyn, self.lim, self.p.box)
            self.assertTrue(rep.within(), (method, rep))  # the baseline is a fair one: at the limits,
            self.assertGreater(rep.voltage, 0.999, method)  # and within them
            self.assertLess(T, base.duration, method)
            self.assertLess(base.duration, geo.script.duration, method)  # TOPP beats the planner's time law
        ok = {n: t for n, t in self.res.candidates.items() if t is not None}
        self.assertGreaterEqual(len(ok), 2, self.res.candidates)
        self.assertEqual(self.res.loops, min(ok, key=ok.get))
        self.assertLessEqual(self.res.solution.T, min(ok.values()))
        self.assertLess(self.res.stretch - 1.0, 1e-2)  # the checks between the NLP's points moved it little

    def test_fallback_when_every_solve_fails(self):
        # IPOPT stopped after 2 iterations: the fastest TOPP-timed max-phase script, within the limits
        tp = to.TimeOptimalPlanner(self.p, self.lim, extra_counts=1, max_iter=2)
        res = tp.plan(self.c, self.c, 0.3)
        self.assertIsNone(res.solution)
        self.assertIn("Maximum_Iterations_Exceeded", res.fallback)
        self.assertEqual(res.candidates, {1: None, 2: None})
        self.assertEqual(res.script.duration, min(res.baseline.values()))
        self.assertTrue(res.limits.within(), res.limits)
        self.assertAlmostEqual(res.script.predicted_final_psi3, 0.3, delta=1e-9)

    # -- the planner's method -----------------------------------------------------------------
    def test_planner_method_and_bad_input(self):
        p = self.p
        p.actuator_limits = self.lim
        try:
            plan = p.plan_reorient(
                [self.c[0], self.c[1], 0.3], self.delta, relative=True, method="time_optimal", loop_count=self.res.loops
            )
            self.assertEqual(plan.method, "time_optimal")
            self.assertEqual(plan.loop_count, self.res.loops)
            self.assertAlmostEqual(plan.predicted_final_psi3, 0.3 + self.delta, delta=1e-9)
            self.assertAlmostEqual(plan.script.duration, self.res.script.duration, delta=1e-9)
            k = plan.knots(p.system)
            self.assertLessEqual(np.max(np.diff(k["t"])), plan.knot_spacing * (1 + 1e-9))
            self.assertAlmostEqual(k["psi3"][-1], plan.target_psi3, delta=1e-7)
            with self.assertRaisesRegex(PlanError, "not finite"):
                p.plan_reorient([self.c[0], self.c[1], 0.0], math.nan, method="time_optimal")
            with self.assertRaisesRegex(PlanError, "loop count 0"):
                p.plan_reorient([self.c[0], self.c[1], 0.0], 1.0, method="time_optimal", loop_count=0)
            with self.assertRaisesRegex(PlanError, "outside"):
                p.plan_reorient([self.c[0], 9.0, 0.0], 1.0, method="time_optimal")
            with self.assertRaisesRegex(PlanError, "time_optimal.*no loop family"):
                p.plan_loops([self.c[0], self.c[1], 0.0], 2, 0.1, method="time_optimal")
        finally:
            del p.actuator_limits
        with self.assertRaisesRegex(to.TimeOptimalError, "voltage_fraction = 0"):
            to.ActuatorLimits.from_rig(self.rig, voltage_fraction=0.0)
        with self.assertRaisesRegex(to.TimeOptimalError, "velocity limit of arm 1 = -1"):
            to.ActuatorLimits((0.6, 0.6), (-1.0, 8.0)).validate()
        with self.assertRaisesRegex(to.TimeOptimalError, "motor parameter 'resistance' = 0"):
            to.MotorModel(resistance=0.0).validate()


if __name__ == "__main__":
    unittest.main()
