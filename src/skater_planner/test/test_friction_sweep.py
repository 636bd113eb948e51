#!/usr/bin/env python3
"""Friction-aware planning from anywhere (issue 16 part 1): a sweep of random start shapes, start
psi3 and targets (fixed seed) on the rig's physics (tilt, tether, Coulomb, stiction; skater_sim's
rig mode).  Every case must end within the planner's tolerance of the target under the model,
or be refused as Unreachable with a reason whose torque this test recomputes independently
(from the URDF's masses, not the planner's code), and those must stay a small, printed share.
A subset is run through the C++ simulator (skater_sim's sim_prescribed), which must agree with
the model.  Runs on 2 processes."""

import math
import multiprocessing
import os
import subprocess
import unittest

import numpy as np

from skater_description.model import inertia_coefficients, load_rig
from skater_planner.friction import BodyModel, FreeJointParams, FrictionAwarePlanner, Unreachable
from skater_planner.models import default_urdf
from skater_planner.planner import PlanError, Planner, PlannerConfig
from skater_planner.sim_check import inertia_min, stick_slip_bound
from skater_planner.systems import SkaterSystem

N, SEED = 200, 16
MAX_UNREACHABLE_SHARE = 0.05  # a few off-balance end shapes may slide; more would hide failures
RIG = load_rig(default_urdf())
K = inertia_coefficients(RIG, "pinned")
# skater_sim's rig mode: the URDF's <dynamics> plus config/rig_physics.yaml's tether, tilt and
# rotor (the C++ cross-check below asserts the simulator prints these)
RIGLIKE = FreeJointParams.for_rig(RIG)


def make_planner():
    cfg = PlannerConfig.from_rig(RIG, max_velocity=5.0, max_acceleration=60.0)
    return FrictionAwarePlanner(Planner(SkaterSystem(K, "pinned"), cfg, "pinned"), BodyModel(K, RIG, RIGLIKE))


def cases():
    rng = np.random.default_rng(SEED)
    lo = np.array([RIG.limits[j].lower for j in RIG.joint_names[:2]])
    hi = np.array([RIG.limits[j].upper for j in RIG.joint_names[:2]])
    return [
        (rng.uniform(lo, hi), float(rng.uniform(-math.pi, math.pi)), float(rng.uniform(-math.pi, math.pi)))
        for _ in range(N)
    ]


def rest_torque(psi3, shape, par=RIGLIKE):
    """Tilt + tether torque on the free joint at rest, written out again from the masses and
    centres of mass of the URDF's links (sum m_i x_i in the middle body's frame, rotated by psi3)."""
    X = RIG.mass_moment(np.array([shape[0]]), np.array([shape[1]]))[:, 0]
    world = np.array([[math.cos(psi3), -math.sin(psi3)], [math.sin(psi3), math.cos(psi3)]]) @ X
    downhill = np.array([math.cos(par.tilt_direction), math.sin(par.tilt_direction)])
    g = par.gravity * math.sin(par.tilt_angle) * np.array([downhill[0], downhill[1], 0.0])
    tilt = np.cross(np.r_[world, 0.0], g)[2]  # (r x F)_z of the weight's downhill component
    return float(tilt - par.tether_stiffness * (psi3 - par.tether_neutral))


_FA = None


def _run(c):
    global _FA
    if _FA is None:
        _FA = make_planner()
    shape, psi30, target = c
    try:
        plan = _FA.plan_reorient([shape[0], shape[1], psi30], target)
    except Unreachable as e:
        return ("unreachable", e.reason, e.torque, str(e))
    except PlanError as e:
        return ("failed", str(e))
    t = np.linspace(0.0, plan.script.duration, 4000)
    pos = plan.script.eval(t)[0]
    return (
        "ok",
        plan.predicted_final_psi3,
        plan.target_psi3,
        plan.loop_count,
        pos.min(axis=1),
        pos.max(axis=1),
        plan.script.end,
    )


class FrictionSweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cases = cases()
        with multiprocessing.get_context("fork").Pool(2) as pool:
            cls.results = pool.map(_run, cls.cases, chunksize=1)
        cls.fa = make_planner()

    def test_every_case_reaches_the_target_or_is_genuinely_unreachable(self):
        tol = self.fa.tolerance
        box = self.fa.planner.box
        unreachable = []
        failed = [(c, r[1]) for c, r in zip(self.cases, self.results) if r[0] == "failed"]
        for (shape, psi30, target), msg in failed:
            print(f"  FAILED ({shape[0]:.3f}, {shape[1]:.3f}) psi3 {psi30:+.4f} -> {target:+.4f}: {msg}")
        self.assertEqual(len(failed), 0, f"{len(failed)} of {len(self.cases)} cases neither reached nor refused")
        for (shape, psi30, target), r in zip(self.cases, self.results):
            with self.subTest(shape=tuple(shape), psi30=psi30, target=target):
                if r[0] == "ok":
                    _, final, goal, n, lo, hi, end = r
                    self.assertAlmostEqual(math.remainder(goal - target, 2 * math.pi), 0.0, places=9)
                    self.assertLessEqual(abs(final - goal), tol, f"misses by {final - goal:.3g} rad")
                    for i in range(2):
                        self.assertGreaterEqual(lo[i], min(shape[i], box.lower[i]) - 1e-9)
                        self.assertLessEqual(hi[i], max(shape[i], box.upper[i]) + 1e-9)
                else:
                    _, reason, torque, msg = r
                    goal = psi30 + math.remainder(target - psi30, 2 * math.pi)
                    unreachable.append((shape, goal, reason, msg))
                    # the reason, recomputed: at rest at the goal with the arms at the end shape
                    # (the start shape pulled inside the margin box) the torque exceeds the limit
                    end = np.clip(shape, box.lower, box.upper)
                    mine = rest_torque(goal, end)
                    self.assertAlmostEqual(mine, torque, delta=1e-9 + 1e-6 * abs(mine), msg=msg)
                    self.assertIn(reason, ("hold", "slide"), msg)  # 'short' would need max_loops loops: none here
                    limit = RIGLIKE.static_torque if reason == "hold" else RIGLIKE.coulomb_torque
                    self.assertGreater(abs(mine), limit, msg)
                    self.assertIn(f"{abs(limit):.4g}", msg)
        share = len(unreachable) / len(self.cases)
        print(
            f"friction sweep: {len(self.cases) - len(unreachable)} of {len(self.cases)} reach the target within "
            f"{tol:g} rad; {len(unreachable)} unreachable ({100 * share:.1f} %):"
        )
        for shape, goal, reason, msg in unreachable:
            print(f"  ({shape[0]:.3f}, {shape[1]:.3f}) -> {goal:+.4f}: {reason}: {msg}")
        self.assertLessEqual(share, MAX_UNREACHABLE_SHARE)

    def test_a_subset_agrees_with_the_cpp_simulator(self):
        exe = sim_prescribed()
        if exe is None:
            self.skipTest(
                "sim_prescribed (skater_sim) is not built: CMAKE_PREFIX_PATH has no lib/skater_sim/sim_prescribed"
            )
        picked = [(c, r) for c, r in zip(self.cases, self.results) if r[0] == "ok" and r[3] <= 3][:6]
        compared = 0
        for (shape, psi30, target), r in picked:
            plan = self.fa.plan_reorient([shape[0], shape[1], psi30], target)
            if not plan.prediction.settle_time < 4.5:
                continue  # the C++ run holds 5 s after the script: compare where the body has stopped
            # the C++ body starts at psi3 = 0: turn the world by psi30 instead (tilt direction and
            # tether neutral relative to the start)
            opts = [
                f"free_joint/tilt_direction={RIGLIKE.tilt_direction - psi30!r}",
                f"free_joint/tether_neutral={RIGLIKE.tether_neutral - psi30!r}",
            ]
            physics, rows = run_cpp(exe, plan.script, 5.0, opts)
            for key, field in (
                ("free_joint/coulomb_torque", "coulomb_torque"),
                ("free_joint/static_torque", "static_torque"),
                ("free_joint/damping", "damping"),
                ("free_joint/tether_stiffness", "tether_stiffness"),
                ("free_joint/tilt_angle", "tilt_angle"),
                ("motor/rotor_inertia", "rotor_inertia"),
            ):
                self.assertAlmostEqual(physics[key], getattr(RIGLIKE, field), delta=1e-12, msg=key)
            cpp_final = psi30 + rows[-1, 1]
            t_end = rows[-1, 0]
            model = float(plan.prediction.at(t_end))
            # the model at the C++ integrator's own step (1e-4 s: 2500 Hz x 4 substeps)
            fine_run = BodyModel(K, RIG, RIGLIKE, step=1e-4).simulate(plan.script, psi30)
            fine = float(fine_run.at(t_end))
            inertia = inertia_min(K, plan.script)
            e_fine = stick_slip_bound(fine_run, RIGLIKE, inertia)
            e_plan = stick_slip_bound(plan.prediction, RIGLIKE, inertia)
            print(
                f"C++ check ({shape[0]:.3f}, {shape[1]:.3f}) psi3 {psi30:+.3f} -> {plan.target_psi3:+.4f} "
                f"({plan.loop_count} loops, {plan.method}): model {model - plan.target_psi3:+.2e} (at the C++ step "
                f"{fine - plan.target_psi3:+.2e}), C++ {cpp_final - plan.target_psi3:+.2e} rad; |C++ - model| at one "
                f"step {abs(cpp_final - fine):.2e} <= {2 * e_fine:.2e}"
            )
            # two first-order integrators of the same stick-slip motion at the same step: each within
            # e_fine of the exact motion
            self.assertLessEqual(abs(cpp_final - fine), 2 * e_fine)
            # the plan reaches the target within its tolerance under its model (step 2e-4 s); the
            # C++ motion is within e_plan + e_fine of that model's
            self.assertLessEqual(abs(cpp_final - plan.target_psi3), self.fa.tolerance + e_plan + e_fine)
            compared += 1
        self.assertGreaterEqual(compared, 3)


def sim_prescribed():
    for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        p = os.path.join(d, "lib", "skater_sim", "sim_prescribed")
        if os.access(p, os.X_OK):
            return p
    return None


def run_cpp(exe, script, hold, options):
    """(physics dict, rows t psi3 p stuck) of skater_sim's free joint under the script's arms."""
    t = np.append(np.arange(0.0, script.duration, 1e-3), script.duration)
    p, v, _ = script.eval(t)
    text = "\n".join(f"{a:.9f} {b:.12f} {c:.12f} {d:.12f} {e:.12f}" for a, b, c, d, e in zip(t, p[0], p[1], v[0], v[1]))
    out = subprocess.run(
        [exe, default_urdf(), "rig", str(hold), *options], input=text, capture_output=True, text=True, timeout=300
    )
    if out.returncode != 0:
        raise RuntimeError(out.stderr)
    physics, rows = {}, []
    for line in out.stdout.splitlines():
        if line.startswith("#"):
            key, val = line[1:].split()
            if key != "inertia":
                physics[key] = float(val)
        else:
            rows.append([float(x) for x in line.split()])
    return physics, np.array(rows)


if __name__ == "__main__":
    unittest.main()
