#!/usr/bin/env python3
"""URDF of Example Satellite 1: it is exactly the generator's output from the YAML model (no
hand-copied numbers), parses back to the same M_ij/K_ij, and its yaw-pitch-roll shoulder chain
reproduces the shoulder rotations from the joint angles the CLI/playback write."""

import os
import sys
import unittest

import numpy as np
import yaml

try:
    import skater_planner.spatial  # noqa: F401
except ImportError:  # source tree without a catkin build
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
from skater_planner.spatial import appb, so3
from skater_planner.spatial.io import matrix_rpy, quaternion, rpy_matrix, shoulder_joint_angles
from skater_planner.spatial.playback import Trajectory
from skater_planner.spatial.urdf_io import model_from_urdf, urdf_from_dict

URDF = appb.package_path("urdf", "spatial_example_satellite_1.urdf")
YAML = appb.package_path("config", "spatial_example_satellite_1.yaml")


def axis_rot(axis, a):
    return so3.rot(np.array(axis, float), a)


class TestUrdf(unittest.TestCase):
    def test_committed_urdf_is_generated(self):
        with open(YAML) as f:
            gen = urdf_from_dict(yaml.safe_load(f), source="config/spatial_example_satellite_1.yaml")
        with open(URDF) as f:
            self.assertEqual(f.read(), gen, "regenerate: scripts/spatial_urdf -o urdf/spatial_example_satellite_1.urdf")

    def test_urdf_parses_to_same_model(self):
        with open(URDF) as f:
            mu = model_from_urdf(f.read(), "urdf")
        my = appb.example_satellite_1()
        for k in my.M:
            self.assertLess(np.abs(mu.M[k] - my.M[k]).max(), 1e-12, k)
        for k in my.K:
            self.assertLess(np.abs(mu.K[k] - my.K[k]).max(), 1e-12, k)

    def test_joint_chain_convention(self):
        rng = np.random.default_rng(2)
        S1 = so3.random_rotations(50, rng)
        S3 = so3.random_rotations(50, rng)
        q = shoulder_joint_angles(S1, S3)
        for i in range(50):
            for S, (y, p, r) in ((S1[i], q[i, :3]), (S3[i], q[i, 3:])):
                chain = axis_rot([0, 0, 1], y) @ axis_rot([0, 1, 0], p) @ axis_rot([1, 0, 0], r)
                self.assertLess(np.abs(chain - S).max(), 1e-12)
        R = so3.random_rotations(20, rng)
        self.assertLess(np.abs(np.stack([rpy_matrix(*x) for x in matrix_rpy(R)]) - R).max(), 1e-12)
        qq = quaternion(R)
        self.assertLess(np.abs(np.linalg.norm(qq, axis=1) - 1).max(), 1e-14)

    def test_bad_urdf_named(self):
        with open(URDF) as f:
            text = f.read()
        with self.assertRaisesRegex(so3.SpatialError, "joint 'arm1_pitch_joint' axis"):
            model_from_urdf(text.replace('<axis xyz="0 1 0" />', '<axis xyz="1 0 0" />', 1), "u")
        with self.assertRaisesRegex(so3.SpatialError, "link 'arm1_link' is missing"):
            model_from_urdf(text.replace('"arm1_link"', '"armX_link"'), "u")


class TestPlaybackCore(unittest.TestCase):
    def doc(self):
        return {
            "joint_names": [
                "arm1_yaw_joint",
                "arm1_pitch_joint",
                "arm1_roll_joint",
                "arm2_yaw_joint",
                "arm2_pitch_joint",
                "arm2_roll_joint",
            ],
            "t": [0.0, 1.0, 2.0],
            "positions": [[0] * 6, [1] * 6, [2] * 6],
            "attitude_xyzw": [[0, 0, 0, 1], [0, 0, 1, 0], [0, 0, 0, -1]],
        }

    def test_sample(self):
        tr = Trajectory.from_dict(self.doc())
        p, q = tr.sample(0.5)
        self.assertTrue(np.allclose(p, 0.5))
        self.assertAlmostEqual(float(np.linalg.norm(q)), 1.0)
        p, _ = tr.sample(99.0)
        self.assertTrue(np.allclose(p, 2.0))

    def test_bad_trajectories_named(self):
        d = self.doc()
        d["t"] = [0.0, 1.0, 1.0]
        with self.assertRaisesRegex(so3.SpatialError, "increase strictly"):
            Trajectory.from_dict(d)
        d = self.doc()
        d["positions"][1][2] = float("nan")
        with self.assertRaisesRegex(so3.SpatialError, "'positions' has a non-finite value at sample 1"):
            Trajectory.from_dict(d)
        d = self.doc()
        d["attitude_xyzw"][2] = [0, 0, 0, 2]
        with self.assertRaisesRegex(so3.SpatialError, r"attitude_xyzw\[2\] has norm 2"):
            Trajectory.from_dict(d)
        d = self.doc()
        d["joint_names"][0] = "shoulder"
        with self.assertRaisesRegex(so3.SpatialError, "joint_names"):
            Trajectory.from_dict(d)


if __name__ == "__main__":
    unittest.main()
