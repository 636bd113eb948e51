#!/usr/bin/env python3
"""skater_planner.friction: the free joint's body model against closed forms and conservation
laws, and the friction-aware planner's solve.  (The cross-check against skater_sim's C++ physics
is the system test tests/test/test_friction_model.py.)"""

import dataclasses
import math
import unittest

import numpy as np

from skater_description.model import inertia_coefficients, load_rig
from skater_planner.curves import Line
from skater_planner.friction import BodyModel, FreeJointParams, FrictionAwarePlanner
from skater_planner.models import default_urdf
from skater_planner.planner import PlanError, Planner, PlannerConfig
from skater_planner.reconstruction import line_integral
from skater_planner.script import Script, time_segment
from skater_planner.systems import SkaterSystem

RIG = load_rig(default_urdf())
K = inertia_coefficients(RIG, "pinned")
SYSTEM = SkaterSystem(K, "pinned")
# a rig-like model: skater_sim's rig mode (the URDF's <dynamics> plus skater_description's
# config/rig_physics.yaml; the values the planner node gets come from the sim node itself)
RIGLIKE = FreeJointParams.for_rig(RIG)


def planner(v=5.0, a=60.0):
    return Planner(SYSTEM, PlannerConfig.from_rig(RIG, max_velocity=v, max_acceleration=a), "pinned")


def held(shape):
    """A script that holds the arms at shape (no segments)."""
    return Script(np.asarray(shape, dtype=float), 0.0)


def line_script(a, b, v, acc):
    s = Script(np.asarray(a, dtype=float), 0.0)
    s.segments.append(time_segment(Line(np.asarray(a, float), np.asarray(b, float)), v, acc, "move"))
    return s


class Params(unittest.TestCase):
    def test_bad_values_name_key_and_range(self):
        with self.assertRaisesRegex(PlanError, r"free_joint/coulomb_torque.*-0\.1.*\[0, 1\] N m"):
            FreeJointParams(coulomb_torque=-0.1).validate()
        with self.assertRaisesRegex(PlanError, r"static_torque.*at least.*coulomb_torque"):
            FreeJointParams(coulomb_torque=1e-3, static_torque=5e-4).validate()
        with self.assertRaisesRegex(PlanError, r"tilt_angle.*nan"):
            FreeJointParams(tilt_angle=float("nan")).validate()

    def test_mapping_nested_strict_and_loose(self):
        m = {
            "free_joint": {"coulomb_torque": 4e-4, "static_torque": 5e-4},
            "gravity": 9.8,
            "inertia": "pinned",
            "motor": {"rotor_inertia": 1e-6, "resistance": 2.0},
        }
        p = FreeJointParams.from_mapping(m, strict=False)
        self.assertEqual((p.coulomb_torque, p.static_torque, p.gravity, p.rotor_inertia), (4e-4, 5e-4, 9.8, 1e-6))
        with self.assertRaisesRegex(PlanError, "'inertia' unknown"):
            FreeJointParams.from_mapping(m, strict=True)
        with self.assertRaisesRegex(PlanError, "must be a number"):
            FreeJointParams.from_mapping({"free_joint/damping": "x"})
        self.assertEqual(FreeJointParams.from_mapping(p.as_mapping()), p)

    def test_bad_step(self):
        with self.assertRaisesRegex(PlanError, "integration step"):
            BodyModel(K, RIG, FreeJointParams(), step=0.1)


class BodyModelPhysics(unittest.TestCase):
    def test_frictionless_equals_geometric_phase(self):
        # no torque on the free joint: p stays 0 and psi3 follows eq. 2.5 (the planner's
        # Gauss-Legendre prediction), along the script and at its end
        plan = planner().plan_reorient([2.5, 2.5, 0.3], 1.2, relative=True)
        pr = BodyModel(K, RIG, FreeJointParams(), step=1e-4).simulate(plan.script, 0.3)
        t = np.linspace(0.0, plan.script.duration, 200)
        self.assertLess(np.max(np.abs(pr.at(t) - plan.script.psi3_at(SYSTEM, t))), 1e-6)
        self.assertAlmostEqual(pr.final_psi3, plan.geometric_final_psi3, delta=1e-6)
        self.assertLess(np.max(np.abs(pr.momentum)), 1e-15)

    def test_coulomb_viscous_coast_down_closed_form(self):
        # arms held: I w' = -tau_c - c w, so w stops at t_s = I/c ln(1 + c w0 / tau_c) after
        # turning (I/c)(w0 + tau_c/c)(1 - exp(-c t_s / I)) - tau_c t_s / c
        tc, c, w0 = 4e-4, 2e-4, 0.1
        shape = (2.0, 3.5)
        bm = BodyModel(K, RIG, FreeJointParams(coulomb_torque=tc, static_torque=tc, damping=c), step=1e-4)
        inertia = sum(bm.a(*shape))
        pr = bm.simulate(held(shape), 0.0, momentum_0=inertia * w0)
        ts = inertia / c * math.log(1.0 + c * w0 / tc)
        angle = inertia / c * (w0 + tc / c) * (1.0 - math.exp(-c * ts / inertia)) - tc * ts / c
        self.assertAlmostEqual(pr.final_psi3, angle, delta=1e-5 * angle)
        self.assertAlmostEqual(pr.settle_time, ts, delta=2e-3)
        # and the Coulomb-only case: angle I w0^2 / (2 tau_c)
        bm = BodyModel(K, RIG, FreeJointParams(coulomb_torque=tc, static_torque=tc), step=1e-4)
        pr = bm.simulate(held(shape), 0.0, momentum_0=inertia * w0)
        self.assertAlmostEqual(pr.final_psi3, inertia * w0**2 / (2 * tc), delta=1e-5)

    def test_tether_oscillates_at_its_natural_frequency(self):
        kt, shape = 1e-3, (3.0, 3.0)
        bm = BodyModel(K, RIG, FreeJointParams(tether_stiffness=kt), step=1e-4)
        inertia = sum(bm.a(*shape))
        pr = bm.simulate(held(shape), 0.05, max_settle=3.0)
        w = math.sqrt(kt / inertia)
        self.assertLess(np.max(np.abs(pr.psi3 - 0.05 * np.cos(w * pr.t))), 2e-6)

    def test_tilt_conserves_energy_and_pulls_downhill(self):
        # frictionless, tilted shaft, arms held at an unbalanced shape: the body swings in the
        # potential V = -g sin(alpha) X . d; T + V is conserved
        par = FreeJointParams(tilt_angle=0.05, tilt_direction=0.7)
        shape = (1.5, 4.0)
        bm = BodyModel(K, RIG, par, step=1e-4)
        pr = bm.simulate(held(shape), 0.2, max_settle=4.0)
        inertia = sum(bm.a(*shape))
        X = bm.mass_moment(*shape)[:, 0]
        d = np.array([math.cos(0.7), math.sin(0.7)])

        def V(psi):
            c, s = np.cos(psi), np.sin(psi)
            return (
                -par.gravity * math.sin(par.tilt_angle) * ((c * X[0] - s * X[1]) * d[0] + (s * X[0] + c * X[1]) * d[1])
            )

        E = 0.5 * pr.momentum**2 / inertia + V(pr.psi3)
        self.assertGreater(np.ptp(pr.psi3), 0.1, "the body did not swing")
        self.assertLess(np.ptp(E) / np.ptp(V(pr.psi3)), 1e-4)
        # it swings about the minimum of V, where the mass moment points downhill
        lo = float(pr.psi3[np.argmin(V(pr.psi3))])
        c, s = math.cos(lo), math.sin(lo)
        wx, wy = c * X[0] - s * X[1], s * X[0] + c * X[1]
        self.assertAlmostEqual(math.remainder(math.atan2(wy, wx) - 0.7, 2 * math.pi), 0.0, delta=0.02)

    def test_stiction_holds_under_a_gentle_move_but_not_a_fast_one(self):
        bm = BodyModel(K, RIG, RIGLIKE, step=2e-4)
        slow = line_script((2.0, 2.0), (2.3, 2.2), 0.05, 0.002)  # reaction ~1e-5 N m << break-away
        pr = bm.simulate(slow, 0.0)
        self.assertGreater(abs(line_integral(SYSTEM, slow.segments[0].curve)), 1e-2, "the move has a geometric drift")
        self.assertEqual(pr.final_psi3, 0.0, "stuck: the body must not move at all")
        fast = line_script((2.0, 2.0), (2.3, 2.2), 5.0, 60.0)
        pf = bm.simulate(fast, 0.0)
        self.assertGreater(abs(pf.final_psi3), 1e-3, "a fast move must break the body away")

    def test_rig_like_friction_changes_the_phase_and_converges_in_the_step(self):
        plan = planner().plan_reorient([3.1, 3.1, 0.0], 0.01, relative=True)
        a = BodyModel(K, RIG, RIGLIKE, step=2e-4).simulate(plan.script, 0.0)
        b = BodyModel(K, RIG, RIGLIKE, step=5e-5).simulate(plan.script, 0.0)
        self.assertGreater(
            abs(a.final_psi3 - plan.geometric_final_psi3), 2e-3, "friction should matter for a 10 mrad correction"
        )
        self.assertLess(abs(a.final_psi3 - b.final_psi3), 2e-5)
        self.assertTrue(math.isfinite(a.settle_time))


def step_by_step(bm, script, psi, p=0.0, max_settle=30.0):
    """BodyModel.simulate written as plain calls of BodyModel.advance (the scheme's definition):
    (psi3, momentum, friction impulse, settle time)."""
    T, ts, dt, arm, inertia, X, _ = bm._script_samples(script)
    stuck = abs((p - arm[0]) / float(inertia[0])) < bm.params.stick_velocity
    psis, ps, impulse = [psi], [p], 0.0
    for k in range(ts.size - 1):
        psi, p, stuck, lam = bm.advance(
            psi,
            p,
            stuck,
            arm[k],
            arm[k + 1],
            inertia[k],
            inertia[k + 1],
            0.5 * (X[0, k] + X[0, k + 1]),
            0.5 * (X[1, k] + X[1, k + 1]),
            dt,
        )
        impulse += lam
        psis.append(psi)
        ps.append(p)
    ie = float(sum(bm.a(script.end[0], script.end[1])))
    par, t, run, settle = bm.params, T, 0, math.inf
    free = par.static_torque == 0.0 and par.tether_stiffness == 0.0 and par.tilt_angle == 0.0
    for _ in range(int(math.ceil(max_settle / bm.step))):
        psi, p, stuck, lam = bm.advance(psi, p, stuck, 0.0, 0.0, ie, ie, float(X[0, -1]), float(X[1, -1]), bm.step)
        impulse += lam
        psis.append(psi)
        ps.append(p)
        t += bm.step
        run = run + 1 if stuck else 0
        if run >= 2 or (free and abs(p) < 1e-15):
            settle = t - T
            break
    return np.array(psis), np.array(ps), impulse, settle


class StepLoop(unittest.TestCase):
    """simulate's loop (Python, and the compiled src/body_loop.c when built) is BodyModel.advance
    step by step, bit for bit: stick, break-away both ways, slip stopping within a step, the hold
    after the script, tilt in any direction, the frictionless rest."""

    @staticmethod
    def cases():
        tilted = dataclasses.replace(RIGLIKE, tilt_direction=0.7, tether_neutral=0.3)
        sticky = FreeJointParams(
            coulomb_torque=1.5e-3,
            static_torque=2e-3,
            damping=2e-5,
            tether_stiffness=1e-5,
            tilt_angle=5e-4,
            tilt_direction=-2.0,
        )
        p = planner()
        return [
            (RIGLIKE, p.plan_reorient([3.1, 3.1, 0.0], 0.01, relative=True).script, 0.0, 0.0),
            (tilted, p.plan_reorient([2.6, 3.4, 1.0], -0.6, relative=True).script, 1.0, 0.0),
            (sticky, line_script((2.0, 2.0), (2.6, 2.3), 5.0, 60.0), -0.4, 0.0),
            (RIGLIKE, line_script((2.0, 2.0), (2.3, 2.2), 0.05, 0.002), 0.2, 0.0),
            (RIGLIKE, held((3.0, 2.5)), 0.0, 2e-4),
            (RIGLIKE, held((3.0, 2.5)), 0.0, -2e-4),
            (FreeJointParams(), p.plan_reorient([2.5, 2.5, 0.3], 0.4, relative=True).script, 0.3, 0.0),
        ]

    def test_simulate_is_advance_step_by_step(self):
        for i, (par, script, psi, p) in enumerate(self.cases()):
            bm = BodyModel(K, RIG, par, step=2e-4)
            bm.compiled = False
            pr = bm.simulate(script, psi, momentum_0=p)
            psis, ps, impulse, settle = step_by_step(bm, script, psi, p)
            np.testing.assert_array_equal(pr.psi3, psis, err_msg=f"case {i}")
            np.testing.assert_array_equal(pr.momentum, ps, err_msg=f"case {i}")
            self.assertEqual(pr.friction_impulse, impulse, f"case {i}")
            self.assertEqual(pr.settle_time, settle, f"case {i}")

    def test_compiled_loop_is_the_python_loop(self):
        from skater_planner.friction import compiled_loop_available

        if not compiled_loop_available():
            self.skipTest(
                "libskater_planner_body.so is not built or not on the library path (catkin_make builds it, "
                "devel/setup.bash puts devel/lib on LD_LIBRARY_PATH): only the Python loop runs here"
            )
        fa = FrictionAwarePlanner(planner(), BodyModel(K, RIG, RIGLIKE))
        cases = self.cases() + [
            (RIGLIKE, fa.plan_reorient([3.11, 3.108, 0.77], math.pi / 2, relative=True).script, 0.77, 0.0)
        ]
        for i, (par, script, psi, p) in enumerate(cases):
            for step in (2e-4, 1e-3):
                bm = BodyModel(K, RIG, par, step=step)
                a = bm.simulate(script, psi, momentum_0=p)
                bm.compiled = False
                b = bm.simulate(script, psi, momentum_0=p)
                for f in ("t", "psi3", "momentum"):
                    np.testing.assert_array_equal(getattr(a, f), getattr(b, f), err_msg=f"case {i}, step {step}: {f}")
                self.assertEqual(
                    (a.friction_impulse, a.settle_time, a.duration),
                    (b.friction_impulse, b.settle_time, b.duration),
                    f"case {i}, step {step}",
                )


class FrictionAware(unittest.TestCase):
    def test_solves_the_target_against_the_model(self):
        base = planner()
        fa = FrictionAwarePlanner(base, BodyModel(K, RIG, RIGLIKE), tolerance=5e-5)
        for start, delta in (
            ([3.1, 3.1, 0.0], math.pi / 2),
            ([3.1, 3.1, 1.0], -math.pi / 4),
            ([3.1, 3.1, -2.0], 0.004),
            ([2.5, 3.5, 0.5], -0.012),
            ([3.1, 3.1, 0.0], 3.14),
            ([3.1, 3.1, 0.0], -3.14),
        ):
            plan = fa.plan_reorient(start, delta, relative=True)
            goal = start[2] + delta
            self.assertAlmostEqual(plan.target_psi3, goal, places=12)
            self.assertLess(abs(plan.predicted_final_psi3 - goal), 5e-5)
            # an independent simulation of the returned script (half the step) agrees with its
            # prediction to the model's own step error, which grows with the script's stick-slip
            # transitions (doc/planner.md: ~1e-3 rad between the steps 2e-4 and 2.5e-5 s over 56 s)
            again = BodyModel(K, RIG, RIGLIKE, step=1e-4).simulate(plan.script, start[2])
            self.assertLess(abs(again.final_psi3 - goal), 1e-4 + 1e-3 * plan.script.duration / 56.0)
            # the frictionless plan of the same family misses by ten times the tolerance or more:
            # the solve had something to do (the max-phase loops' 4 mrad correction: 0.6 mrad)
            geo = base.plan_reorient(start, delta, relative=True, method=plan.method)
            self.assertGreater(
                abs(BodyModel(K, RIG, RIGLIKE).simulate(geo.script, start[2]).final_psi3 - goal), 10 * fa.tolerance
            )
            self.assertIn("+friction", plan.model)
            pts = plan.script.eval(np.linspace(0, plan.script.duration, 2000))[0]
            box = base.box
            for i in range(2):
                self.assertGreaterEqual(pts[i].min(), box.lower[i] - 1e-9)
                self.assertLessEqual(pts[i].max(), box.upper[i] + 1e-9)
            k = plan.knots(SYSTEM)
            self.assertAlmostEqual(k["psi3"][0], start[2], places=12)

    def check_loop_count(self, base, method, start, delta):
        """The friction-aware plan of `method` needs more loops than the geometric one, and the
        fewest of the family's largest phase that reach: one fewer cannot, at any offset."""
        fa = FrictionAwarePlanner(base, BodyModel(K, RIG, RIGLIKE), tolerance=5e-5)
        goal = start[2] + delta
        geo = base.plan_reorient(start, delta, relative=True, method=method)
        plan = fa.plan_reorient(start, delta, relative=True, method=method)
        self.assertEqual(plan.method, method)
        self.assertLessEqual(abs(plan.predicted_final_psi3 - goal), fa.tolerance)
        self.assertGreater(plan.loop_count, geo.loop_count)
        fam = base.family(method)
        sign = math.copysign(1.0, delta)
        short = base.plan_reorient(
            start,
            goal + sign * (plan.loop_count - 1) * fam.max_phase * (1 - 1e-4) - geo.loop_count * geo.phase_per_loop,
            shorter_way=False,
            loop_count=plan.loop_count - 1,
            method=method,
        )
        got = BodyModel(K, RIG, RIGLIKE).simulate(short.script, start[2]).final_psi3
        self.assertGreater(sign * (goal - got), fa.tolerance, "one loop fewer at the largest phase still reaches")
        # the reported prediction is the model's own run of the returned script (not a coarse one);
        # (at 56 s and many stick-slip transitions the model itself moves by ~1e-3 rad between the
        # steps 2e-4 and 2.5e-5 s: doc/planner.md)
        again = BodyModel(K, RIG, RIGLIKE).simulate(plan.script, start[2])
        self.assertEqual(again.final_psi3, plan.predicted_final_psi3)
        return plan, geo

    def test_loop_count_chosen_with_friction(self):
        # issue 16: at the shipped speeds (config/planner.yaml: 2 rad/s, 8 rad/s^2) from (3.472,
        # 1.314) by -2.0 rad friction eats so much of each circle that the base plan's 4 loops (and
        # the old secant's, which kept them) miss by 0.42 rad or more at every offset
        self.check_loop_count(planner(2.0, 8.0), "sinusoid", [3.472, 1.314, 0.0], -2.0)
        # the max-phase loops at the rig's speeds from the balanced shape by -3.14 rad: the base
        # plan's 5 loops of the largest phase give -2.44 rad under the model
        self.check_loop_count(planner(), "max_phase", [3.1, 3.1, 0.0], -3.14)

    def test_default_family_falls_back_to_circles_under_friction(self):
        """+3.14 rad from the balanced shape at 5 rad/s, 60 rad/s^2: no count of max-phase loops
        gets there under the model (their phase saturates near +3.13 rad at seven loops), seven
        circles do. Asked for max_phase: refused ('short'); by default: the circles."""
        from skater_planner.friction import Unreachable

        base = planner()
        self.assertEqual(base.config.method, "max_phase")
        fa = FrictionAwarePlanner(base, BodyModel(K, RIG, RIGLIKE))
        start, delta = [3.1, 3.1, 0.0], 3.14
        with self.assertRaises(Unreachable) as cm:
            fa.plan_reorient(start, delta, relative=True, method="max_phase")
        self.assertEqual(cm.exception.reason, "short")
        plan = fa.plan_reorient(start, delta, relative=True)
        self.assertEqual(plan.method, "sinusoid")
        self.assertLessEqual(abs(plan.predicted_final_psi3 - delta), fa.tolerance)
        again = BodyModel(K, RIG, RIGLIKE, step=1e-4).simulate(plan.script, start[2])
        self.assertLess(abs(again.final_psi3 - delta), 1e-4)
        fa.fallbacks = {}
        with self.assertRaises(Unreachable):
            fa.plan_reorient(start, delta, relative=True)

    def test_unreachable_when_the_body_cannot_rest_at_the_target(self):
        # a 10x tilt: the arms held off balance at (1.5, 4.5) give up to ~4.6e-3 N m, far above
        # the break-away torque, except near two headings; a target where it exceeds it is refused
        from skater_planner.friction import Unreachable

        par = FreeJointParams(coulomb_torque=4e-4, static_torque=5e-4, tilt_angle=5e-3)
        fa = FrictionAwarePlanner(planner(), BodyModel(K, RIG, par))
        shape = (1.5, 4.5)
        X = RIG.mass_moment(np.array([shape[0]]), np.array([shape[1]]))[:, 0]
        heading = math.atan2(X[1], X[0])  # torque g sin(a) |X| sin(psi3 + heading) (downhill along +x)
        goal = math.pi / 2 - heading  # the torque's largest value
        torque = par.gravity * math.sin(par.tilt_angle) * math.hypot(*X) * math.sin(goal + heading)
        self.assertGreater(abs(torque), par.static_torque)
        with self.assertRaises(Unreachable) as cm:
            fa.plan_reorient([shape[0], shape[1], goal - 0.3], goal, target_shape=shape)
        self.assertEqual(cm.exception.reason, "hold")
        self.assertAlmostEqual(abs(cm.exception.torque), abs(torque), delta=1e-9)
        self.assertIn(f"{par.static_torque:.4g} N m", str(cm.exception))

    def test_frictionless_model_leaves_the_plan_alone(self):
        fa = FrictionAwarePlanner(planner(), BodyModel(K, RIG, FreeJointParams()))
        plan = fa.plan_reorient([3.1, 3.1, 0.0], 1.0, relative=True)
        self.assertLess(abs(plan.friction_offset), 1e-5)
        self.assertLessEqual(plan.friction_iterations, 1)

    def test_bad_options(self):
        with self.assertRaisesRegex(PlanError, "tolerance"):
            FrictionAwarePlanner(planner(), BodyModel(K, RIG, FreeJointParams()), tolerance=0.0)
        with self.assertRaisesRegex(PlanError, "max_iterations"):
            FrictionAwarePlanner(planner(), BodyModel(K, RIG, FreeJointParams()), max_iterations=0)


if __name__ == "__main__":
    unittest.main()
