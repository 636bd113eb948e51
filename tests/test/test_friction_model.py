#!/usr/bin/env python3
"""The planner's friction-aware body model (skater_planner.friction) against the simulator's own
physics (skater_sim::Physics, its C++ variational integrator with Karnopp stick-slip) on the same
prescribed arm motions: two independent implementations of the free joint's equations.

The C++ side runs through `sim_prescribed` (skater_sim/tools), which also prints the physics it
uses; the Python model is built from those printed values, so no parameter is copied here.
"""

import math
import os
import subprocess
import unittest

import numpy as np
import rospkg

from skater_description.model import inertia_coefficients, load_rig
from skater_planner.friction import BodyModel, FreeJointParams
from skater_planner.models import default_urdf
from skater_planner.planner import Planner, PlannerConfig
from skater_planner.sim_check import inertia_min, stick_slip_bound
from skater_planner.systems import SkaterSystem


def sim_prescribed():
    """The sim_prescribed executable of this workspace (devel space)."""
    for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        p = os.path.join(d, "lib", "skater_sim", "sim_prescribed")
        if os.access(p, os.X_OK):
            return p
    raise RuntimeError("sim_prescribed not found in CMAKE_PREFIX_PATH (build skater_sim)")


def run_cpp(script, mode, hold, *options):
    """(physics dict, array of t psi3 p stuck) from the C++ simulator."""
    t = np.append(np.arange(0.0, script.duration, 1e-3), script.duration)
    p, v, _ = script.eval(t)
    text = "\n".join(f"{a:.9f} {b:.12f} {c:.12f} {d:.12f} {e:.12f}" for a, b, c, d, e in zip(t, p[0], p[1], v[0], v[1]))
    out = subprocess.run(
        [sim_prescribed(), default_urdf(), mode, str(hold), *options],
        input=text,
        capture_output=True,
        text=True,
        timeout=300,
    )
    if out.returncode != 0:
        raise RuntimeError(out.stderr)
    physics, rows = {}, []
    for line in out.stdout.splitlines():
        if line.startswith("#"):
            key, val = line[1:].split()
            physics[key] = val if key == "inertia" else float(val)
        else:
            rows.append([float(x) for x in line.split()])
    return physics, np.array(rows), len(t)


class FrictionModelVsSimulator(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospkg.RosPack().get_path("skater_sim")  # fail early with a clear message if it is not built
        cls.rig = load_rig(default_urdf())
        cls.k = inertia_coefficients(cls.rig, "pinned")
        cls.planner = Planner(
            SkaterSystem(cls.k, "pinned"),
            PlannerConfig.from_rig(cls.rig, max_velocity=5.0, max_acceleration=60.0),
            "pinned",
        )

    def compare(self, mode, options, cases, tol_final, tol_path):
        for start, delta in cases:
            # the memo's circles, as before the planner's default became max_phase (issue 16): the
            # paths these bounds were set on (the max-phase loops' corners add stick-slip
            # transitions, whose timing each integrator resolves at its own step: doc/planner.md)
            plan = self.planner.plan_reorient(start, delta, relative=True, method="sinusoid")
            physics, cpp, n = run_cpp(plan.script, mode, 5.0, *options)
            self.assertEqual(physics["inertia"], "pinned")
            params = FreeJointParams.from_mapping({k: v for k, v in physics.items() if k != "inertia"}, strict=False)
            py = BodyModel(self.k, self.rig, params, step=1e-4).simulate(plan.script, 0.0)
            # the C++ body starts at psi3 = 0 and is held for 5 s after the script: compare at the
            # same times (the Python model holds on until the body sticks; past that it stays)
            # two first-order stick-slip integrators at the same step: each within the derived
            # bound of its transitions (sim_check.stick_slip_bound) of the exact motion, on top of
            # the smooth dynamics' tolerance (tol_final, tol_path: no friction, no transitions)
            if params.coulomb_torque or params.static_torque:
                slip = 2.0 * stick_slip_bound(py, params, inertia_min(self.k, plan.script), at=cpp[:, 0])
            else:  # no friction: no transitions to misplace
                slip = np.zeros(len(cpp))
            diff = np.abs(py.at(cpp[:, 0]) - cpp[:, 1])
            path = np.max(diff[:n] - slip[:n])
            final = diff[-1]
            with self.subTest(mode=mode, options=options, delta=delta):
                print(
                    f"{mode} {options} delta {delta:+.4f}: frictionless {plan.geometric_final_psi3:+.6f}, "
                    f"C++ {cpp[-1, 1]:+.7f}, Python {float(py.at(cpp[-1, 0])):+.7f} rad at {cpp[-1, 0]:.2f} s; "
                    f"|diff| {final:.2e} there (stick-slip bound {slip[-1]:.2e}), along the script max |diff| "
                    f"{np.max(diff[:n]):.2e}, beyond the bound {path:+.2e}"
                )
                self.assertLess(final, tol_final + slip[-1])
                self.assertLess(path, tol_path)
                if params.coulomb_torque and py.settle_time < 4.9:
                    self.assertEqual(cpp[-1, 3], 1, "the C++ body should be stuck at the end, as the Python one")
            if params.coulomb_torque:
                # friction matters here: both move away from the frictionless prediction by more than
                # ten times what they may differ by
                self.assertGreater(abs(cpp[-1, 1] - plan.geometric_final_psi3), 10 * (tol_final + slip[-1]))

    def test_rig_physics(self):
        cases = [
            ([3.1, 3.1, 0.0], math.pi / 2),
            ([3.1, 3.1, 0.0], -math.pi / 4),
            ([2.5, 2.5, 0.0], 0.01),
            ([3.1, 3.1, 0.0], -0.004),
        ]
        self.compare("rig", [], cases, tol_final=1e-7, tol_path=1e-7)  # the smooth part: as memo-ideal

    def test_rig_physics_strong_tilt_and_tether(self):
        cases = [([2.0, 4.0, 0.0], 0.7), ([3.1, 3.1, 0.0], -0.05)]
        self.compare(
            "rig",
            [
                "free_joint/tilt_angle=0.01",
                "free_joint/tilt_direction=1.0",
                "free_joint/tether_stiffness=1e-3",
                "free_joint/tether_neutral=0.3",
            ],
            cases,
            tol_final=1e-7,
            tol_path=1e-7,
        )  # the body swings ~1 rad on the tilt for seconds; the smooth part as memo-ideal

    def test_memo_ideal(self):
        cases = [([3.1, 3.1, 0.0], math.pi / 2), ([2.5, 2.5, 0.0], -0.5)]
        self.compare("memo-ideal", [], cases, tol_final=1e-7, tol_path=1e-7)

    def test_memo_ideal_with_a_heavy_rotor(self):
        # the rotors turn with the arms (k11, k33 + J_r, k22 - 2 J_r): a large J_r makes a slip visible
        cases = [([3.1, 3.1, 0.0], math.pi / 2), ([2.5, 3.5, 0.0], -0.5)]
        self.compare("memo-ideal", ["motor/rotor_inertia=1e-3"], cases, tol_final=1e-7, tol_path=1e-7)


if __name__ == "__main__":
    unittest.main()
