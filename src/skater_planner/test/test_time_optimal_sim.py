#!/usr/bin/env python3
"""Time-optimal plans (issue 16 part 4) through skater_sim's physics (sim_prescribed: the arms
follow the plan exactly, the C++ integrator moves the free joint).  Memo-ideal physics (the
plan's model): psi3 within the derived bound of the simulator's midpoint rule at every sample,
and the arm torques the simulated motion needs (finite differences of the full Lagrangian with
the simulator's momentum) within the motor's voltage.  Rig physics (friction, tether, tilt,
rotor): the deviation and the voltage needed are printed (the plan is for the frictionless
model).  +90 and +180 deg from the middle of the limits.  Needs casadi and the built tool;
skipped, saying so, without them."""

import math
import unittest

import numpy as np

from skater_planner.models import default_urdf, make_planner
from skater_planner.sim_check import (
    chord_rule_bound,
    command_period,
    find_sim_prescribed,
    lagrangian_torques,
    run_prescribed,
    sim_state,
)

try:
    import casadi  # noqa: F401
except ImportError:  # pragma: no cover
    casadi = None
else:
    from skater_planner import time_optimal as to

EXE = find_sim_prescribed()
PRINT_ROUNDING = 1e-10  # rad: the tool prints psi3 and reads the samples to 1e-12 rad (12 decimals)


@unittest.skipIf(casadi is None, "casadi not importable: run scripts/pydeps.sh")
@unittest.skipIf(
    EXE is None, "sim_prescribed (skater_sim) is not built: CMAKE_PREFIX_PATH has no lib/skater_sim/sim_prescribed"
)
class TestTimeOptimalSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.p, cls.rig = make_planner("pinned")
        cls.c = cls.p.box.centre
        cls.lim = to.limits_for(cls.p)
        cls.plans = {
            d: cls.p.plan_reorient([cls.c[0], cls.c[1], 0.0], d, relative=True, method="time_optimal")
            for d in (math.pi / 2, math.pi)
        }

    def probe_times(self, plan):
        seg = plan.script.segments[-1]
        nodes = plan.script.offsets[-2] + seg.curve.t * (seg.duration / seg.curve.T)
        return np.concatenate([0.5 * (nodes[:-1] + nodes[1:]), nodes[:-1] + 5e-5, nodes[1:] - 5e-5])

    def test_memo_ideal(self):
        m = self.lim.motor
        for delta, plan in self.plans.items():
            with self.subTest(delta=delta):
                phys, rows = run_prescribed(EXE, default_urdf(), "memo-ideal", plan.script, hold=0.2)
                self.assertEqual(to.MotorModel.from_params(phys), m)  # the simulator's motor is the plan's
                self.assertEqual(phys["motor/rotor_inertia"], 0.0)
                self.assertEqual(phys["free_joint/coulomb_torque"], 0.0)
                substep = command_period() / phys["substeps"]
                bound = chord_rule_bound(self.p.system, self.p.box, plan.script, substep) + PRINT_ROUNDING
                # each row is the state at the first substep k h >= t - h/2 (sim_prescribed's loop),
                # not at t itself: compare with the model there (rows where that is a tie: skipped)
                x = rows[:, 0] / substep - 0.5
                clear = np.abs(x - np.round(x)) > 1e-6
                t_sim = substep * np.ceil(x[clear])
                model = plan.script.psi3_at(self.p.system, t_sim)
                err = rows[clear, 1] - model
                self.assertGreater(np.count_nonzero(clear), 0.9 * rows.shape[0])
                print(
                    f"time-optimal {math.degrees(delta):+.0f} deg: {plan.loop_count} loops, "
                    f"{plan.script.duration:.4f} s; memo-ideal simulator - model: final {err[-1]:+.3e} rad, "
                    f"max {np.max(np.abs(err)):.3e} rad (bound {bound:.3e})"
                )
                self.assertLessEqual(np.max(np.abs(err)), bound)
                self.assertLess(abs(plan.predicted_final_psi3 - plan.target_psi3), 1e-9)
                self.assertLess(np.max(np.abs(rows[:, 2])), 1e-12)  # no torque on the free joint: p = 0
                t = self.probe_times(plan)
                tau = lagrangian_torques(self.p.system.k, sim_state(self.p.system.k, plan.script, rows), t)[1:]
                _, v, _ = plan.script.eval(t)
                volt = np.max(np.abs(m.voltage(tau, v)))
                fd_err = 1e-6  # N m, test_time_optimal's finite-difference bound
                self.assertLessEqual(volt, self.lim.voltage + m.resistance * fd_err / m.torque_constant)
                self.assertLessEqual(np.max(np.abs(tau)), min(self.lim.effort) + fd_err)

    def test_rig_deviation_reported(self):
        m = self.lim.motor
        for delta, plan in self.plans.items():
            phys, rows = run_prescribed(EXE, default_urdf(), "rig", plan.script, hold=3.0)
            self.assertEqual(phys["free_joint/coulomb_torque"], self.rig.free_joint.friction)
            self.assertGreater(phys["motor/rotor_inertia"], 0.0)
            jr = phys["motor/rotor_inertia"]
            k = self.p.system.k.with_rotors(jr)
            t = self.probe_times(plan)
            tau = lagrangian_torques(k, sim_state(k, plan.script, rows), t)[1:]
            _, v, _ = plan.script.eval(t)
            volt = np.max(np.abs(m.voltage(tau, v)))
            print(
                f"time-optimal {math.degrees(delta):+.0f} deg on rig physics: psi3 "
                f"{rows[-1, 1] - plan.target_psi3:+.4e} "
                f"rad from the target {3.0:.0f} s after the script (stuck: {bool(rows[-1, 3])}); voltage needed "
                f"{volt:.4f} V of {self.lim.voltage:g} V (rotor {jr:g} kg m^2 and friction, not in the plan's model)"
            )
            self.assertTrue(np.isfinite(rows[-1, 1]))


if __name__ == "__main__":
    unittest.main()
