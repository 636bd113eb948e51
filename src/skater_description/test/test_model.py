#!/usr/bin/env python3
"""Unit tests of the inertia model: k_ij against an independent computation, and bad URDFs.

The independent computation uses neither the lumping nor the k_ij formulas of model.py: it runs
forward kinematics over every URDF link (fixed ones included) with its full 3-D inertia tensor,
takes link velocities by central finite differences of the link frames, and polarises the
kinetic energy T(theta_dot) into a mass matrix. For the free-floating case it subtracts the
centre-of-mass kinetic energy |P|^2 / 2m (zero linear momentum).
"""

import math
import os
import re
import unittest

import numpy as np

from skater_description import model

HERE = os.path.dirname(os.path.abspath(__file__))
URDF = os.path.join(HERE, "..", "urdf", "skater.urdf")


def _rot(rpy):
    return model._rpy_matrix(rpy)


def _rotz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


class IndependentKinetics:
    """Kinetic energy of all URDF links by forward kinematics + finite differences."""

    def __init__(self, path):
        from urdf_parser_py.urdf import URDF as U

        self.robot = U.from_xml_file(path)

    def poses(self, q):
        """World (R, p) of every link for joint positions q (dict), base at the origin."""
        out = {}

        def visit(link, R, p):
            out[link] = (R, p)
            for jname, child in self.robot.child_map.get(link, []):
                j = self.robot.joint_map[jname]
                o = j.origin
                Rj = _rot(o.rpy) if o is not None else np.eye(3)
                pj = np.array(o.xyz) if o is not None else np.zeros(3)
                Rc, pc = R @ Rj, R @ pj + p
                if j.type in ("revolute", "continuous"):
                    axis = np.array(j.axis)
                    assert np.allclose(axis, [0, 0, 1])
                    Rc = Rc @ _rotz(q[jname])
                visit(child, Rc, pc)

        visit(self.robot.get_root(), np.eye(3), np.zeros(3))
        return out

    def kinetic(self, q, qd, free=False, h=1e-6):
        qp = {k: q[k] + h * qd[k] for k in q}
        qm = {k: q[k] - h * qd[k] for k in q}
        P0, Pp, Pm = self.poses(q), self.poses(qp), self.poses(qm)
        T, mom, mtot = 0.0, np.zeros(3), 0.0
        for link in self.robot.links:
            ine = link.inertial
            if ine is None:
                continue
            c = np.array(ine.origin.xyz) if ine.origin is not None else np.zeros(3)
            Rc = _rot(ine.origin.rpy) if ine.origin is not None else np.eye(3)
            i = ine.inertia
            I = np.array([[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]])
            R, p = P0[link.name]
            Rp, pp = Pp[link.name]
            Rm, pm = Pm[link.name]
            v = ((Rp @ c + pp) - (Rm @ c + pm)) / (2 * h)
            W = (Rp - Rm) / (2 * h) @ R.T  # skew(omega) in the world frame
            w = np.array([W[2, 1], W[0, 2], W[1, 0]])
            Iw = R @ Rc @ I @ Rc.T @ R.T
            T += 0.5 * ine.mass * v @ v + 0.5 * w @ Iw @ w
            mom += ine.mass * v
            mtot += ine.mass
        if free:
            T -= 0.5 * mom @ mom / mtot
        return T

    def mass_matrix_theta(self, psi1, psi2, psi3, free=False):
        """M in absolute angles (theta1, theta2, theta3) = (psi1+psi3, psi3, psi2+psi3)."""
        q = {"free_joint": psi3, "arm1_joint": psi1, "arm2_joint": psi2}

        def T(td):  # td = theta_dot
            qd = {"free_joint": td[1], "arm1_joint": td[0] - td[1], "arm2_joint": td[2] - td[1]}
            return self.kinetic(q, qd, free)

        E = np.eye(3)
        M = np.zeros((3, 3))
        for a in range(3):
            M[a, a] = 2 * T(E[a])
        for a in range(3):
            for b in range(a + 1, 3):
                M[a, b] = M[b, a] = T(E[a] + E[b]) - 0.5 * (M[a, a] + M[b, b])
        return M


class TestKAgainstIndependentKinetics(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rig = model.load_rig(URDF)
        cls.ind = IndependentKinetics(URDF)

    def _check(self, mode):
        k = model.inertia_coefficients(self.rig, mode)
        rng = np.random.default_rng(20261214)
        for _ in range(8):
            psi1, psi2 = (
                rng.uniform(lim.lower, lim.upper)
                for lim in (self.rig.limits[model.ARM1_JOINT], self.rig.limits[model.ARM2_JOINT])
            )
            psi3 = rng.uniform(-math.pi, math.pi)
            Mi = self.ind.mass_matrix_theta(psi1, psi2, psi3, free=(mode == "free"))
            Mk = k.mass_matrix(psi1, psi2)
            scale = np.abs(Mi).max()
            err = np.abs(Mi - Mk).max() / scale
            self.assertLess(err, 1e-9, f"{mode} at psi=({psi1:.3f},{psi2:.3f}): rel err {err:.2e}\n{Mi}\n{Mk}")

    def test_pinned(self):
        self._check("pinned")

    def test_free(self):
        self._check("free")

    def test_pinned_has_no_arm_arm_coupling_and_free_does(self):
        kp = model.inertia_coefficients(self.rig, "pinned")
        kf = model.inertia_coefficients(self.rig, "free")
        self.assertEqual(kp.k13, 0.0)
        self.assertGreater(kf.k13, 0.0)  # eps13 |d1| |d3|: the arms point opposite ways at home
        # zero linear momentum only removes kinetic energy
        for p in ((1.0, 2.0), (3.0, 4.5), (5.0, 1.2)):
            d = np.linalg.eigvalsh(kp.mass_matrix(*p) - kf.mass_matrix(*p))
            self.assertGreaterEqual(d.min(), -1e-15)

    def test_b_matches_momentum_conservation(self):
        # with zero angular momentum, [1 1 1] M theta_dot = 0 along u, b (Prop. 2)
        for mode in model.MODES:
            k = model.inertia_coefficients(self.rig, mode)
            for psi1, psi2 in ((1.0, 2.0), (4.0, 1.5)):
                b1, b2 = k.b(psi1, psi2)
                for u1, u2 in ((1.0, 0.0), (0.0, 1.0), (0.3, -0.7)):
                    p3 = b1 * u1 + b2 * u2
                    td = np.array([u1 + p3, p3, u2 + p3])
                    self.assertAlmostEqual(np.ones(3) @ k.mass_matrix(psi1, psi2) @ td, 0.0, places=15)


class TestMemoParameterSets(unittest.TestCase):
    def test_overrides_load(self):
        cfg = os.path.join(HERE, "..", "config")
        for f in ("memo_rig_k.yaml", "memo_example2_k.yaml"):
            k = model.load_k(override=os.path.join(cfg, f))
            self.assertTrue(k.source.startswith("override:"))
            b1, b2 = k.b(1.0, 2.0)
            self.assertTrue(math.isfinite(b1) and math.isfinite(b2))

    def test_override_rejects_indefinite(self):
        with self.assertRaisesRegex(model.ModelError, "positive definite"):
            model.k_from_mapping(dict(k11=1, k12=5, k13=0, k22=1, k23=0, k33=1))


class TestBadUrdf(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(URDF) as f:
            cls.xml = f.read()

    def _rejects(self, xml, pattern):
        with self.assertRaisesRegex(model.ModelError, pattern):
            model.load_rig(xml)

    def test_missing_joint(self):
        xml = self.xml.replace('joint name="arm2_joint"', 'joint name="arm2_hinge"')
        self._rejects(xml, "joint 'arm2_joint' is missing")

    def test_non_positive_mass(self):
        xml = self.xml.replace('<mass value="0.253"/>', '<mass value="-0.253"/>', 1)
        self._rejects(xml, r"link 'arm1_weight'.*mass.*-0.253.*> 0")
        xml = self.xml.replace('<mass value="0.115"/>', '<mass value="0"/>', 1)
        self._rejects(xml, r"link 'middle_body'.*mass")

    def test_inertia_not_positive_definite(self):
        xml = re.sub(
            r'(<link name="arm2">\s*<inertial>.*?)izz="[^"]*"', r'\1izz="-1e-3"', self.xml, count=1, flags=re.S
        )
        self._rejects(xml, "link 'arm2'.*not positive definite")

    def test_inertia_unphysical(self):
        xml = re.sub(
            r'(<link name="motor1">\s*<inertial>.*?)izz="[^"]*"', r'\1izz="1.0"', self.xml, count=1, flags=re.S
        )
        self._rejects(xml, "link 'motor1'.*triangle inequality")

    def test_limits_outside_open_interval(self):
        for lo, hi in (("0.0", "5.370"), ("0.848", "6.3"), ("-1", "2"), ("3", "2")):
            xml = self.xml.replace('lower="0.848" upper="5.370"', f'lower="{lo}" upper="{hi}"', 1)
            self._rejects(xml, rf"joint 'arm1_joint'.*lower=\"{float(lo)}\" upper=\"{float(hi)}\"")

    def test_wrong_axis(self):
        xml = self.xml.replace('<axis xyz="0 0 1"/>\n    <limit', '<axis xyz="0 1 0"/>\n    <limit', 1)
        self._rejects(xml, "joint 'arm1_joint'.*axis")

    def test_com_off_axis(self):
        xml = self.xml.replace('<origin xyz="0.162 0 0.024"', '<origin xyz="0.162 0.01 0.024"', 1)
        self._rejects(xml, "link 'arm1'.*off the home x axis")

    def test_not_xml(self):
        self._rejects("<robot", "does not parse")

    def test_good_one_loads(self):
        rig = model.load_rig(self.xml)
        self.assertAlmostEqual(rig.total_mass, 1.147, places=12)
        self.assertEqual(rig.limits["arm1_joint"].lower, 0.848)


if __name__ == "__main__":
    unittest.main()
