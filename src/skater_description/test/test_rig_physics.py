#!/usr/bin/env python3
"""config/rig_physics.yaml (skater_description.rig_physics) and KCoefficients.with_rotors: the
file's values lie in its own ranges, bad files and values are named, the rig mode is built from
the URDF's free joint, and the rotor correction keeps what a rotor cannot change."""

import math
import os
import tempfile
import unittest

import numpy as np

from skater_description import model, rig_physics

HERE = os.path.dirname(os.path.abspath(__file__))
URDF = os.path.join(HERE, "..", "urdf", "skater.urdf")


class RigPhysicsFile(unittest.TestCase):
    def setUp(self):
        self.phys = rig_physics.load()
        self.dir = tempfile.mkdtemp(prefix="skater_rig_physics_")
        self.addCleanup(__import__("shutil").rmtree, self.dir, True)

    def write(self, text):
        path = os.path.join(self.dir, f"f{len(os.listdir(self.dir))}.yaml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_every_value_in_its_range_and_rig_mode_from_the_urdf(self):
        for key, v in self.phys.rig.items():
            self.assertTrue(self.phys.ranges[key].contains(v), key)
        rig = model.load_rig(URDF)
        m = self.phys.rig_mode(rig.free_joint.friction, rig.free_joint.damping)
        self.assertEqual(m["free_joint/coulomb_torque"], rig.free_joint.friction)
        self.assertEqual(m["free_joint/damping"], rig.free_joint.damping)
        self.assertEqual(
            m["free_joint/static_torque"], self.phys.rig["free_joint/static_ratio"] * rig.free_joint.friction
        )
        self.assertGreaterEqual(m["free_joint/static_torque"], m["free_joint/coulomb_torque"])
        for key in set(m) - {"free_joint/coulomb_torque", "free_joint/static_torque", "free_joint/damping"}:
            self.assertEqual(m[key], self.phys.rig[key], key)

    def test_range_ends(self):
        r = self.phys.ranges["free_joint/stick_velocity"]  # (0, 1]: 0 excluded, 1 included
        self.assertFalse(r.contains(0.0))
        self.assertTrue(r.contains(1e-300))
        self.assertTrue(r.contains(1.0))
        self.assertFalse(r.contains(math.nextafter(1.0, 2.0)))
        for bad in (math.nan, math.inf, True, "1e-3"):
            self.assertFalse(r.contains(bad), bad)
        self.assertEqual(r.text(), "(0, 1] rad/s")
        self.assertEqual(self.phys.ranges["free_joint/tilt_direction"].text(), "[-2 pi, 2 pi] rad")

    def test_bad_values_name_key_value_and_range(self):
        with self.assertRaisesRegex(
            rig_physics.RigPhysicsError, r"'free_joint/tilt_angle' = 0.3 must be in \[0, 0.2\] rad"
        ):
            self.phys.check("free_joint/tilt_angle", 0.3)
        with self.assertRaisesRegex(
            rig_physics.RigPhysicsError,
            r"'free_joint/static_torque' = 0.001 must be at least "
            r"'free_joint/coulomb_torque' = 0.002 N m",
        ):
            self.phys.check("free_joint/static_torque", 1e-3, {"free_joint/coulomb_torque": 2e-3})
        with self.assertRaisesRegex(rig_physics.RigPhysicsError, "'stops/stiffness' has no range"):
            self.phys.check("stops/stiffness", 1.0)
        with self.assertRaisesRegex(
            rig_physics.RigPhysicsError, r"'free_joint/coulomb_torque' = -0.001 must be in \[0, 1\] N m"
        ):
            self.phys.rig_mode(-1e-3, 0.0)
        with self.assertRaisesRegex(rig_physics.RigPhysicsError, r"'free_joint/damping' = -1.0 must be in"):
            self.phys.rig_mode(1e-3, -1.0)

    def test_bad_files_are_named(self):
        good = open(rig_physics.default_path()).read()
        cases = [
            (
                good.replace("free_joint/tilt_angle: 5.0e-4", "free_joint/tilt_angle: 0.5"),
                r"rig: 'free_joint/tilt_angle' = 0.5 must be in \[0, 0.2\] rad",
            ),
            (good.replace("  gravity: 9.81", "  gravity_x: 9.81"), r"rig lacks \['gravity'\]"),
            (
                good.replace("{min: -1.0e+4, max: 1.0e+4", "{min: -1.0e4, max: 1.0e4"),
                r"ranges/free_joint/tether_neutral min = '-1.0e4', max = '1.0e4' must be finite numbers",
            ),
            (
                good.replace("{min: 0.0, max: 0.2, unit: rad}", "{min: 0.0, max: 0.2, units: rad}"),
                r"ranges/free_joint/tilt_angle needs min, max and unit",
            ),
            ("rig: {}\n", r"needs the mappings 'rig' and 'ranges'"),
        ]
        for text, msg in cases:
            self.assertNotEqual(text, good, msg)
            with self.assertRaisesRegex(rig_physics.RigPhysicsError, msg):
                rig_physics.load(self.write(text))
        with self.assertRaisesRegex(rig_physics.RigPhysicsError, "cannot be read"):
            rig_physics.load(os.path.join(self.dir, "none.yaml"))


class Rotors(unittest.TestCase):
    def test_rotor_moves_inertia_from_the_middle_body_to_the_arms(self):
        # a rotor turning with its arm instead of the middle body: the same mass in the same place,
        # so the total inertia about the pivot (a1 + a2 + a3, every shape) does not change, and the
        # momentum per unit arm rate (a1, a3) grows by J_r each (k_ij from the URDF, free and pinned)
        jr = rig_physics.load().rig["motor/rotor_inertia"]
        rig = model.load_rig(URDF)
        rng = np.random.default_rng(3)
        p1, p2 = rng.uniform(0.9, 5.3, 50), rng.uniform(0.9, 5.3, 50)
        for mode in model.MODES:
            k = model.inertia_coefficients(rig, mode)
            kr = k.with_rotors(jr)
            a, ar = np.array(k.a(p1, p2)), np.array(kr.a(p1, p2))
            np.testing.assert_allclose(ar.sum(axis=0), a.sum(axis=0), rtol=1e-14)
            np.testing.assert_allclose(ar[0] - a[0], jr, rtol=1e-9)
            np.testing.assert_allclose(ar[2] - a[2], jr, rtol=1e-9)
            # the kinetic energy of arm-only motion (theta2 fixed) grows by J_r/2 (theta1'^2 + theta3'^2)
            th = np.array([0.7, 0.0, -1.3])
            dT = 0.5 * th @ (kr.mass_matrix(2.0, 4.0) - k.mass_matrix(2.0, 4.0)) @ th
            self.assertAlmostEqual(dT, 0.5 * jr * (th[0] ** 2 + th[2] ** 2), delta=1e-18)
        self.assertIs(type(k.with_rotors(0.0)), model.KCoefficients)
        for bad in (-1e-6, math.nan):
            with self.assertRaisesRegex(model.ModelError, "rotor inertia"):
                k.with_rotors(bad)


if __name__ == "__main__":
    unittest.main()
