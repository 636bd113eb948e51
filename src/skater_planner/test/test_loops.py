"""Loop shapes: best circle, option (a) max-phase loop, option (b) Prop. 4 minimum-effort loops
checked against an independent Fourier-series optimiser and against circles of equal phase."""

import math
import unittest

import numpy as np

from skater_planner import loops as L
from skater_planner.models import make_planner
from skater_planner.reconstruction import area_integral, line_integral
from skater_planner.verify import integrate_script
from skater_planner.script import Script, time_segment


class TestLoops(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.planners = {m: make_planner(m)[0] for m in ("pinned", "free")}

    def test_best_circle_and_max_phase(self):
        for m, p in self.planners.items():
            box = p.box
            c, r, ph = L.best_circle(p.system, box)
            self.assertLessEqual(r, box.radius_at(c) + 1e-12)
            shape = p.family("max_phase").shape
            pts = shape.d0(np.linspace(0, 1, 20001))
            self.assertTrue(box.contains(pts), m)
            self.assertTrue(shape.is_simple(m=600), m)
            a = line_integral(p.system, shape)
            self.assertLess(abs(a - area_integral(p.system, shape)), 1e-9)
            bound = max(L.positive_region_bound(p.system, box))
            # better than any circle, and below the one-sign area bound
            self.assertGreater(abs(a), 1.2 * abs(ph), m)
            self.assertLessEqual(abs(a), bound * (1 + 1e-6), m)

    def test_max_phase_any_margin(self):
        """Issue 16: the max-phase loop at every margin, 0 included (SLSQP ran off to a non-simple
        or far-away loop there; the old shrink loop then never ended or the circle was kept):
        simple, inside the box, within 1 % of the one-sign area bound (a 5-harmonic loop reaches
        99.9 % of it at margin 0.05)."""
        for m, p in self.planners.items():
            for margin in (0.0, 0.2):
                box = make_planner(m, margin=margin)[0].box
                shape = L.max_phase_loop(p.system, box)
                self.assertTrue(box.contains(shape.d0(np.linspace(0, 1, 20001))), (m, margin))
                self.assertTrue(shape.is_simple(m=600), (m, margin))
                bound = max(L.positive_region_bound(p.system, box))
                self.assertGreater(abs(line_integral(p.system, shape)), 0.99 * bound, (m, margin))
        # a runaway candidate (centre far outside the box) is rejected, not shrunk forever
        box = self.planners["pinned"].box
        self.assertEqual(L._fit_factor(L.FourierLoop.circle((3.8e4, -4.1e4), 1.0), box), 0.0)
        f = L._fit_factor(L.FourierLoop.circle(box.centre, 10.0), box)
        self.assertAlmostEqual(f * 10.0, box.radius_at(box.centre) - 1e-6, delta=1e-8)

    def test_prop4_vs_fourier_and_circle(self):
        for m, p in self.planners.items():
            # Prop. 4 shooting through a fixed base point (loops.prop4_from_fourier; the planner's
            # min_effort family now frees the base point: test_min_effort.py)
            sin = p.family("sinusoid")
            phase = 0.2 * sin.sign
            box = p.box
            lo, hi = np.asarray(box.lower), np.asarray(box.upper)
            corners = [np.array([x, y]) for x in (lo[0], hi[0]) for y in (lo[1], hi[1])]
            corner = corners[int(np.argmax([sin.sign * p.system.xi(*c) for c in corners]))]
            inward = (box.centre - corner) / np.linalg.norm(box.centre - corner)
            r0 = math.sqrt(abs(phase) / (math.pi * abs(p.system.xi(*(corner + 0.3 * inward)))))
            dist = 2.2 * r0 + 1e-3
            for _ in range(16):  # the old family's search: move the base inwards until the extremal fits
                try:
                    lp, _, _ = L.prop4_from_fourier(p.system, corner + dist * inward, phase, -inward, r0)
                    if p.box.contains(lp.d0(np.linspace(0, 1, 4001))):
                        break
                except RuntimeError:
                    pass
                dist *= 1.3
            amp = float(np.max(np.linalg.norm(lp.d0(np.linspace(0, 1, 401)) - lp.base[:, None], axis=0)))
            s = np.linspace(0, 1, 2001)
            self.assertTrue(p.box.contains(lp.d0(s)))
            self.assertLess(abs(line_integral(p.system, lp) - phase), 1e-11)
            self.assertLess(np.linalg.norm(lp.d0(np.array([1.0 - 1e-12]))[:, 0] - lp.base), 1e-8)
            speed = np.linalg.norm(lp.d1(s), axis=0)
            self.assertLess(np.ptp(speed) / speed.mean(), 1e-8)  # |u| conserved on an extremal
            e_p4 = float(speed.mean() ** 2)
            # independent optimiser: sine series through the same base point, from a circle guess
            e_f, _, res = L.fourier_min_effort(
                p.system,
                lp.base,
                phase,
                harmonics=24,
                direction=lp.d0(np.array([0.5]))[:, 0] - lp.base,
                radius_hint=0.5 * amp,
            )
            self.assertTrue(res.success, res.message)
            self.assertGreaterEqual(e_f, e_p4 * (1 - 1e-7), m)  # a local optimum: nothing lower nearby
            self.assertLess((e_f - e_p4) / e_p4, 2e-3, m)  # and the optimiser finds it
            # script of the loop integrates to the phase (independent adaptive integrator)
            seg = time_segment(lp, 2.0, 8.0, "loop")
            sc = Script(lp.base, 0.0, [seg])
            self.assertLess(abs(integrate_script(p.system, sc) - phase), 1e-9)
            # best circle of equal phase anywhere in the box needs more effort (1 s loop)
            fam_c = p.family("sinusoid")
            r = fam_c.param_for(abs(phase))
            self.assertGreater((2 * math.pi * r) ** 2, e_p4)


if __name__ == "__main__":
    unittest.main()
