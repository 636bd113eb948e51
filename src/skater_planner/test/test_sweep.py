"""The verification sweep of issue 3: 1000 random start/target pairs per inertia model (10 %
targets of +pi, 10 % of -pi, 20 % target shapes on the singular set), every script integrated by
the independent adaptive integrator: final psi3 within 1e-6 rad of the target, final shape within
1e-9, and every knot of every script inside the joint limits shrunk by the margin."""

import unittest


from skater_planner.models import make_planner
from skater_planner.sweep import run_sweep


class TestSweep(unittest.TestCase):
    def _sweep(self, mode, n, method, seed):
        planner, _ = make_planner(mode)
        r = run_sweep(planner, n=n, seed=seed, method=method)
        print(
            f"{mode}/{method}: n={n} max psi3 err {r['psi3_error'].max():.3g} rad, max shape err "
            f"{r['shape_error'].max():.3g} rad, min distance to margin box {r['min_margin_distance']:.3g} rad "
            f"over {r['samples']} samples, loops {r['loops'].min()}..{r['loops'].max()}"
        )
        self.assertLess(r["psi3_error"].max(), 1e-6)
        self.assertLess(r["shape_error"].max(), 1e-9)
        self.assertGreaterEqual(r["min_margin_distance"], -1e-12)
        self.assertGreater(r["samples"], 1000 * n)
        self.assertGreater(r["loops"].max(), 1)  # multi-loop plans are exercised
        return r

    def test_pinned_1000(self):
        self._sweep("pinned", 1000, "sinusoid", 11)

    def test_free_1000(self):
        self._sweep("free", 1000, "sinusoid", 12)

    def test_max_phase_both_models(self):
        for i, mode in enumerate(("pinned", "free")):
            self._sweep(mode, 150, "max_phase", 13 + i)


if __name__ == "__main__":
    unittest.main()
