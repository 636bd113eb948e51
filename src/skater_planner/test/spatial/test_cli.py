#!/usr/bin/env python3
"""scripter3d end to end (no ROS master): trajectories, PNG, printed errors, bad inputs."""

import os
import subprocess
import sys
import tempfile
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
CLI = os.path.normpath(os.path.join(HERE, "..", "..", "scripts", "scripter3d"))


def run(*args):
    env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
    return subprocess.run([sys.executable, CLI, *args], capture_output=True, text=True, env=env, timeout=120)


class TestCli(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_general_random(self):
        out, png = os.path.join(self.d, "g.yaml"), os.path.join(self.d, "g.png")
        r = run("general", "--random", "4", "--method", "euler", "--out", out, "--png", png, "--dt", "0.2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("predicted attitude error", r.stdout)
        with open(out) as f:
            d = yaml.safe_load(f)
        self.assertLess(d["verified_attitude_error"], 1e-5)
        self.assertEqual(len(d["positions"]), len(d["t"]))
        self.assertGreater(os.path.getsize(png), 10000)

    def test_general_urdf_model(self):
        urdf = os.path.normpath(os.path.join(HERE, "..", "..", "urdf", "spatial_example_satellite_1.urdf"))
        r = run("general", "--model", urdf, "--random", "5", "--method", "euler")
        self.assertEqual(r.returncode, 0, r.stderr)
        err = float(r.stdout.split("attitude ")[-1].split(" rad")[0])
        self.assertLess(err, 1e-5)

    def test_satellite_targets_file(self):
        tf = os.path.join(self.d, "t.yaml")
        with open(tf, "w") as f:
            yaml.safe_dump(
                {"start": {"attitude": {"rpy": [0.1, 0.2, 0.3]}}, "target": {"attitude": {"rotvec": [1.0, -2.0, 0.5]}}},
                f,
            )
        out = os.path.join(self.d, "s.yaml")
        r = run("satellite", "--targets", tf, "--method", "circle", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            self.assertLess(yaml.safe_load(f)["verified_attitude_error"], 1e-6)

    def test_bad_target_named(self):
        tf = os.path.join(self.d, "t.yaml")
        with open(tf, "w") as f:
            yaml.safe_dump({"start": {}, "target": {"attitude": [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}}, f)
        r = run("satellite", "--targets", tf)
        self.assertEqual(r.returncode, 2)
        self.assertIn("target.attitude: not orthogonal", r.stderr)
        with open(tf, "w") as f:
            yaml.safe_dump({"target": {"shoulder1": {"rpy": [0, 0, 2.5]}}}, f)
        r = run("general", "--targets", tf)
        self.assertEqual(r.returncode, 2)
        self.assertIn("S1_target: shoulder rotation 2.5 rad exceeds", r.stderr)
        with open(tf, "w") as f:
            yaml.safe_dump({"target": {"attitude": {"quaternion": [0, 0, 0, 0.5]}}}, f)
        r = run("general", "--targets", tf)
        self.assertIn("target.attitude.quaternion", r.stderr)

    def test_appb(self):
        r = run("appb")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("DIFFER", r.stdout)


if __name__ == "__main__":
    unittest.main()
