#!/usr/bin/env python3
"""Tests of the reconstruction of the memo's printed k_ij (skater_description.memo_check).

They pin down, executably, what doc/model.md claims about the memo's two parameter sets: which
hypotheses reproduce which printed figures to their printing precision, which figures stay
unexplained, and that our URDF model differs from the printed sets. If a printed set in
config/memo_*.yaml, the URDF or model.py changes, these fail rather than the doc drifting.
"""

import math
import unittest

import numpy as np

from skater_description import memo_check as mc
from skater_description import model


class TestPrinted(unittest.TestCase):
    def test_precision_and_agreement(self):
        p = mc.Printed("-0.00624")
        self.assertEqual(p.decimals, 5)
        self.assertTrue(p.agrees(-0.0062449))  # rounds
        self.assertTrue(p.agrees(-0.0062483))  # truncates
        self.assertFalse(p.agrees(-0.006250))
        self.assertFalse(p.agrees(0.00624))
        self.assertEqual(mc.Printed("6.92").decimals, 2)

    def test_sets_load_with_all_keys(self):
        for s in (mc.printed_rig(), mc.printed_example2()):
            self.assertEqual(sorted(s), sorted(mc.KEYS))
            # the same numbers as model.load_k reads (one home: config/memo_*.yaml)
        k = model.load_k(override=mc.package_file("config", "memo_rig_k.yaml"))
        for key, p in mc.printed_rig().items():
            self.assertEqual(k.as_dict()[key], p.value)


class TestRigHypothesis(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.parts = mc.rig_parts()
        cls.printed = mc.printed_rig()
        cls.x_bar, cls.residual = mc.rig_k11_residual(cls.parts, cls.printed)

    def test_memo_data_read_from_urdf(self):
        self.assertAlmostEqual(self.parts.m_total, 1.147, places=12)
        self.assertAlmostEqual(self.parts.m_arm, 0.313, places=12)

    def test_total_mass_is_implied_by_k12_and_k13(self):
        # free-floating, symmetric: k12 = -m_arm r |d|, k13 = (m_arm |d|)^2 / m => m = k12^2 / (k13 r^2)
        p = self.printed
        m_implied = p["k12"].value ** 2 / (abs(p["k13"].value) * self.parts.r**2)
        rel_print = 2 * 0.5e-5 / abs(p["k12"].value) + 0.5e-6 / abs(p["k13"].value)
        self.assertLess(abs(m_implied / self.parts.m_total - 1), rel_print)

    def test_k12_k13_reproduced_by_free_formulas(self):
        # one unknown (bar centre of mass) fitted on k13; k12 is then a genuine check
        self.assertTrue(0.14 < self.x_bar < 0.16, self.x_bar)  # a 30 cm arm bar
        k = mc.memo_rig_hypothesis(self.parts, self.x_bar).as_dict()
        for key in ("k12", "k13", "k23"):
            self.assertTrue(self.printed[key].agrees(k[key]), f"{key}: {k[key]} vs {self.printed[key].text}")

    def test_uniform_30cm_bar_misses_k13(self):
        k = mc.memo_rig_hypothesis(self.parts, 0.15).as_dict()
        self.assertTrue(self.printed["k12"].agrees(k["k12"]))  # truncated
        self.assertFalse(self.printed["k13"].agrees(k["k13"]))  # 0.0021784 vs 0.002176

    def test_printed_k13_sign_is_impossible(self):
        # sign(k12 k13 k23) > 0 for any skater with pivots either side of the middle body and any
        # home orientation of the arms; the printed set has it < 0 (App. C's J39 lacks a minus)
        self.assertLess(mc.coupling_sign({k: p.value for k, p in self.printed.items()}), 0)
        rig = model.load_rig(mc.package_file("urdf", "skater.urdf"))
        self.assertGreater(mc.coupling_sign(model.inertia_coefficients(rig, "free").as_dict()), 0)
        rng = np.random.default_rng(7)
        for _ in range(20):
            m1, m2, m3 = rng.uniform(0.1, 2.0, 3)
            r1, r3 = -rng.uniform(0.05, 1.0), rng.uniform(0.05, 1.0)
            d1, d3 = rng.uniform(0.05, 1.0, 2) * rng.choice([-1, 1], 2)  # either home orientation
            c2 = rng.uniform(-0.04, 0.04)
            arm1 = model.PlanarBody("a1", m1, np.array([d1, 0.0]), 1e-3, np.array([r1, 0.0]))
            arm2 = model.PlanarBody("a2", m3, np.array([d3, 0.0]), 1e-3, np.array([r3, 0.0]))
            mid = model.PlanarBody("m", m2, np.array([c2, 0.0]), 1e-3, np.zeros(2))
            rig = model.Rig(arm1, mid, arm2, {}, model.FreeJointDynamics(0, 0))
            k = model.inertia_coefficients(rig, "free")
            self.assertGreater(mc.coupling_sign(k.as_dict()), 0, k)

    def test_k11_needs_pivot_inertia(self):
        # hypothesis R (pivot inertia + reduced-mass term) leaves a residual that a brass disc of
        # 1-3 cm radius spinning about its own axis supplies ...
        mw = self.parts.m_weight
        self.assertGreater(self.residual, 0.5 * mw * 0.01**2)
        self.assertLess(self.residual, 0.5 * mw * 0.03**2)
        k = mc.memo_rig_hypothesis(self.parts, self.x_bar, weight_own_izz=self.residual)
        self.assertTrue(self.printed["k11"].agrees(k.k11))
        # ... but with the point masses alone it is off by more than the printing precision
        self.assertFalse(self.printed["k11"].agrees(mc.memo_rig_hypothesis(self.parts, self.x_bar).k11))
        # the correct formulas cannot reach the printed k11 with any plausible arm (30 cm reach,
        # weight radius <= 5 cm): free needs I1 = k11 - (e12 + e13)|d|^2, pinned needs I1 = k11 - m|d|^2
        bound = mc.arm_com_inertia_upper_bound(self.parts, self.x_bar, reach=0.3, weight_radius=0.05)
        m, m1 = self.parts.m_total, self.parts.m_arm
        d = math.sqrt(abs(self.printed["k13"].value) * m) / m1
        need_free = self.printed["k11"].value - m1 * (m - m1) / m * d * d
        need_pinned = self.printed["k11"].value - m1 * d * d
        self.assertGreater(need_free, 3 * bound)
        self.assertGreater(need_pinned, 2 * bound)

    def test_k22_unexplained(self):
        # k22 = J2 + 2 m_arm r^2 (free = pinned for the symmetric rig) needs a middle body inertia
        # beyond any layout of 115 g plate + two 203 g motors at the pivots ...
        need = mc.middle_inertia_needed(self.parts, self.printed["k22"].value)
        bound = mc.middle_inertia_upper_bound(self.parts, plate_reach=0.2, motor_radius=0.05)
        self.assertGreater(need, bound)
        # ... and the motors counted with the arms leave 115 g to supply J2 alone (0.88 m plate)
        need_m = mc.middle_inertia_needed(self.parts, self.printed["k22"].value, motors_on_arms=True)
        self.assertGreater(need_m, self.parts.m_plate * 0.2**2)
        # a dropped 1/2 on the rotational terms (k = 2 I + mass terms) would make k22 plausible
        # (J2 = 0.0069: motors + a 0.24 m plate) but k11 impossible with the same slip
        j2_half = need / 2
        self.assertLess(j2_half, bound)
        m, m1 = self.parts.m_total, self.parts.m_arm
        d = math.sqrt(abs(self.printed["k13"].value) * m) / m1
        i1_half = (self.printed["k11"].value - m1 * (m - m1) / m * d * d) / 2
        self.assertGreater(i1_half, 2 * mc.arm_com_inertia_upper_bound(self.parts, self.x_bar, 0.3, 0.05))
        # observation (doc/model.md): arm's hypothesis-R k11 with a 0.15 m bar + 2 m r^2 prints as k22
        self.assertTrue(self.printed["k22"].agrees(mc.k22_copy_observation(self.parts)))

    def test_our_model_differs_from_printed(self):
        rig = model.load_rig(mc.package_file("urdf", "skater.urdf"))
        for mode in model.MODES:
            k = model.inertia_coefficients(rig, mode).as_dict()
            for key in ("k11", "k12", "k13", "k22"):
                p = self.printed[key]
                self.assertFalse(p.agrees(k[key]), f"{mode} {key} = {k[key]} prints as the memo's {p.text}")
                self.assertGreater(abs(k[key] - p.value), 0.05 * abs(p.value), f"{mode} {key}")


class TestSyntheticRigsIndependently(unittest.TestCase):
    """memo_check feeds model.inertia_coefficients() synthetic rigs the URDF test never covers
    (arms pointing outward, asymmetric masses, c2 != 0): check those against the kinetic energy
    of point bodies with spin, polarised into a mass matrix (no k_ij formula involved)."""

    def test_random_planar_rigs(self):
        def rot(a):
            return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])

        perp = rot(math.pi / 2)
        rng = np.random.default_rng(11)
        for _ in range(10):
            m, inertia = rng.uniform(0.1, 2.0, 3), rng.uniform(1e-3, 1e-1, 3)
            r1, r3 = np.array([-rng.uniform(0.05, 1.0), 0.0]), np.array([rng.uniform(0.05, 1.0), 0.0])
            d1, d3, c2 = (np.array([x, 0.0]) for x in rng.uniform(-1.0, 1.0, 3))
            rig = model.Rig(
                model.PlanarBody("a1", m[0], d1, inertia[0], r1),
                model.PlanarBody("mid", m[1], c2, inertia[1]),
                model.PlanarBody("a2", m[2], d3, inertia[2], r3),
                {},
                model.FreeJointDynamics(0.0, 0.0),
            )
            th = rng.uniform(-3.0, 3.0, 3)
            for mode in model.MODES:

                def energy(td):
                    v = [
                        td[1] * rot(th[1]) @ perp @ r1 + td[0] * rot(th[0]) @ perp @ d1,
                        td[1] * rot(th[1]) @ perp @ c2,
                        td[1] * rot(th[1]) @ perp @ r3 + td[2] * rot(th[2]) @ perp @ d3,
                    ]
                    p = sum(mi * vi for mi, vi in zip(m, v))
                    t = 0.5 * sum(mi * vi @ vi for mi, vi in zip(m, v)) + 0.5 * inertia @ td**2
                    return t - (0.5 * p @ p / m.sum() if mode == "free" else 0.0)

                e = np.eye(3)
                mm = np.diag([2 * energy(e[a]) for a in range(3)])
                for a in range(3):
                    for b in range(a + 1, 3):
                        mm[a, b] = mm[b, a] = energy(e[a] + e[b]) - 0.5 * (mm[a, a] + mm[b, b])
                mk = model.inertia_coefficients(rig, mode).mass_matrix(th[0] - th[1], th[2] - th[1])
                self.assertLess(np.abs(mm - mk).max() / np.abs(mm).max(), 1e-12, mode)


class TestExample2(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.printed = mc.printed_example2()

    def test_hypothesis_d_reproduces_all_but_k13(self):
        k = mc.example2_hypothesis().as_dict()
        for key in ("k11", "k12", "k22", "k23", "k33"):
            self.assertTrue(self.printed[key].agrees(k[key]), f"{key}: {k[key]} vs {self.printed[key].text}")
        # k13 = eps13 |d|^2 = 10/3: printed 3.31 is neither rounded nor truncated from it
        self.assertAlmostEqual(k["k13"], 10.0 / 3.0, places=12)
        self.assertFalse(self.printed["k13"].agrees(k["k13"]))

    def test_j_is_no_in_plane_tube_inertia(self):
        ex = mc.Example2()
        self.assertGreater(mc.tube_izz(ex), 3 * 0.25)  # about its centre: >= m L^2 / 12
        # and the stated half-length centre of mass gives only k12 = -2.5 (folded) or +2.5 (App. B home)
        self.assertAlmostEqual(mc.example2_correct(ex, folded=True).k12, -2.5, places=12)
        self.assertAlmostEqual(mc.example2_correct(ex).k12, 2.5, places=12)

    def test_correct_values_differ(self):
        k = mc.example2_correct().as_dict()
        # thin rods, closed form: J = m L^2/12 = 5/6, eps = 10/3, |r| = |d| = 1/2
        expect = dict(k11=2.5, k12=2.5, k13=5.0 / 6.0, k22=35.0 / 6.0, k23=2.5, k33=2.5)
        for key, v in expect.items():
            self.assertAlmostEqual(k[key], v, places=12)
            self.assertFalse(self.printed[key].agrees(k[key]))

    def test_report_runs(self):
        text = mc.report()
        self.assertIn("hyp R", text)
        self.assertIn("k22 needs J2", text)
        self.assertEqual(len(text.splitlines()), 2 + 2 * len(mc.KEYS) + 2)


if __name__ == "__main__":
    unittest.main()
