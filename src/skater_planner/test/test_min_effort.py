#!/usr/bin/env python3
"""Minimum-effort loops (issue 16 part 3): the planner's min_effort family against an independent
direct multiple-shooting transcription (states and piecewise-constant controls, Simpson phase
quadrature, 2.5x finer grid) solved by IPOPT, at phases 0.02 ... 0.7 rad; and against the best
circle of equal phase anywhere in the box.  Needs casadi (scripts/pydeps.sh); skipped, saying
so, where it cannot be imported."""

import unittest

import numpy as np

from skater_planner.models import make_planner
from skater_planner.reconstruction import line_integral

try:
    import casadi as ca
except ImportError:  # pragma: no cover
    ca = None
else:
    from skater_planner.min_effort_reference import reference_effort

PHASES = (0.02, 0.1, 0.3, 0.5, 0.7)  # 0.7: 94 % of the max-phase bound, the loop hugs both limits


@unittest.skipIf(ca is None, "casadi not importable: run scripts/pydeps.sh")
class TestMinEffort(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.p = make_planner("pinned")[0]

    def test_against_independent_nlp(self):
        self._check(PHASES)

    def _check(self, phases):
        from skater_planner.min_effort import best_circle_of_phase, loop_effort

        p = self.p
        fam = p.family("min_effort")
        mp = p.family("max_phase")
        s = np.linspace(0, 1, 20001)
        for ph in phases:
            phase = fam.sign * ph
            lp, _, _ = fam.loop(phase, None)
            self.assertTrue(p.box.contains(lp.d0(s)), ph)
            self.assertLess(abs(line_integral(p.system, lp) - phase), 1e-10, ph)  # adaptive, independent
            e = loop_effort(lp)
            self.assertAlmostEqual(e, lp.effort(period=1.0, m=8192), delta=1e-6 * e)  # Parseval vs samples
            guess, _, _ = mp.loop(phase, mp.centre)  # the reference starts elsewhere: the max-phase
            guess = guess.shifted(1.0)  # shape, another start point
            e_ref = reference_effort(p.system, p.box, phase, guess)
            self.assertLess(abs(e - e_ref) / e_ref, 1e-3, (ph, e, e_ref))  # issue 16: within 0.1 %
            if ph < 0.95 * p.family("sinusoid").max_phase:  # circles reach 0.513 rad at most
                c, r, e_circ = best_circle_of_phase(p.system, p.box, phase)
                self.assertLessEqual(e, e_circ * (1 + 1e-9), ph)  # a circle is one admissible loop

    def test_warm_start_finds_the_cold_start_optimum(self):
        # the family warm-starts from its nearest table entry; an independent cold start from
        # the max-phase shape (another start point) must reach the same loop effort
        from skater_planner.min_effort import PolygonMinEffort

        p = self.p
        fam = p.family("min_effort")
        cold = PolygonMinEffort(p.system, p.box)
        mp = p.family("max_phase")
        for ph in (0.137, 0.61):
            phase = fam.sign * ph
            _, e_warm, st = fam._solve(phase)
            guess, _, _ = mp.loop(phase, mp.centre)
            _, e_cold, _ = cold.solve(phase, guess=guess.shifted(2.0))
            self.assertAlmostEqual(e_warm, e_cold, delta=2e-5 * e_cold, msg=(ph, st))

    def test_smoothing_keeps_a_box_hugging_polygon_inside_and_lowers_its_effort(self):
        # the positive kernel: a polygon running along both limits into the corner (a trig
        # interpolant of it overshoots) stays inside, and its effort cannot grow (Jensen)
        from skater_planner.min_effort import PolygonMinEffort, loop_effort

        p = self.p
        s = PolygonMinEffort(p.system, p.box)
        lo, hi = np.array(p.box.lower), np.array(p.box.upper)
        M = s.M
        u = np.arange(M) / M
        ang = 2 * np.pi * u
        P = np.clip(
            lo[:, None]
            + 1.2 * (hi - lo)[:, None] * np.vstack([0.5 + 0.5 * np.cos(ang), 0.5 + 0.5 * np.sin(ang)])
            - 0.1 * (hi - lo)[:, None],
            lo[:, None],
            hi[:, None],
        )
        lp = s.smooth(P)
        q = lp.d0(np.linspace(0, 1, 20001))
        tail = 1e-9  # smooth() drops harmonics whose amplitudes sum to < 1e-9 rad
        self.assertTrue(
            np.all(q >= lo[:, None] - tail) and np.all(q <= hi[:, None] + tail),
            (np.min(q - lo[:, None]), np.min(hi[:, None] - q)),
        )
        e_poly = M * float(np.sum((np.roll(P, -1, axis=1) - P) ** 2))
        self.assertLessEqual(loop_effort(lp), e_poly)
        self.assertGreater(loop_effort(lp), 0.9 * e_poly)  # and it is still that polygon

    def test_plans_with_min_effort(self):
        plan = self.p.plan_reorient((3.0, 3.0, 0.0), 1.2, method="min_effort")
        self.assertAlmostEqual(plan.predicted_final_psi3, 1.2, places=9)
        self.assertLessEqual(abs(plan.phase_per_loop), self.p.family("min_effort").max_phase)


if __name__ == "__main__":
    unittest.main()
