#!/usr/bin/env python3
"""sim_check.stick_slip_bound on hand-made runs whose transitions are known: the sum it is
defined as (doc/planner.md, "Sweep"), at the end and along the run."""

import unittest
from types import SimpleNamespace

import numpy as np

from skater_planner.sim_check import stick_slip_bound

PAR = SimpleNamespace(static_torque=5e-4, coulomb_torque=4e-4, stick_velocity=1e-3)
INERTIA = 0.02
H = 1e-4


def run_of(steps):
    """A run at step H whose psi3 takes the given steps (0: stuck, +-: slipping that way)."""
    psi3 = np.concatenate([[0.0], np.cumsum(np.asarray(steps, dtype=float))])
    return SimpleNamespace(t=H * np.arange(len(psi3)), psi3=psi3)


class StickSlipBound(unittest.TestCase):
    def test_no_transition_no_bound(self):
        self.assertEqual(stick_slip_bound(run_of([1e-6] * 50), PAR, INERTIA), 0.0)

    def test_one_break_away_and_stick(self):
        # stuck 10 steps, slips 30, stuck 10: the break-away's velocity error lasts 30 steps
        r = run_of([0.0] * 10 + [1e-6] * 30 + [0.0] * 10)
        brk = (PAR.static_torque - PAR.coulomb_torque) / INERTIA
        want = H * brk * 30 * H + PAR.stick_velocity * H
        self.assertAlmostEqual(stick_slip_bound(r, PAR, INERTIA), want, delta=1e-12 * want)

    def test_a_reversal_counts_twice_the_coulomb_torque_until_the_stick(self):
        # break-away, 20 steps one way, reversal, 10 steps the other way, stick
        r = run_of([0.0] * 5 + [1e-6] * 20 + [-1e-6] * 10 + [0.0] * 5)
        brk = (PAR.static_torque - PAR.coulomb_torque) / INERTIA
        rev = 2 * PAR.coulomb_torque / INERTIA
        want = H * (brk * 30 * H + rev * 10 * H) + PAR.stick_velocity * H
        self.assertAlmostEqual(stick_slip_bound(r, PAR, INERTIA), want, delta=1e-12 * want)

    def test_along_the_run_it_grows_then_holds(self):
        r = run_of([0.0] * 10 + [1e-6] * 30 + [0.0] * 10)
        at = r.t
        b = stick_slip_bound(r, PAR, INERTIA, at=at)
        self.assertTrue(np.all(np.diff(b) >= 0.0))
        self.assertEqual(b[10], 0.0)  # nothing before the break-away
        self.assertAlmostEqual(b[-1], stick_slip_bound(r, PAR, INERTIA), delta=1e-18)
        brk = (PAR.static_torque - PAR.coulomb_torque) / INERTIA
        self.assertAlmostEqual(b[25], H * brk * (at[25] - at[11]), delta=1e-18)  # mid-slip: linear in time


if __name__ == "__main__":
    unittest.main()
