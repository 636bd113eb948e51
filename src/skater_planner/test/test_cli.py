"""The scripter CLI: works without a ROS master, --help explains the options, writes YAML/bag
+ PNG whose content matches the plan, and refuses bad input with a clear message."""
import os
import subprocess
import sys
import tempfile
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTER = os.path.join(HERE, "..", "scripts", "scripter")


def run(*args, cwd=None):
    env = dict(os.environ)
    env.pop("ROS_MASTER_URI", None)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:1"  # nothing listens there: no master may be needed
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")
    return subprocess.run([sys.executable, SCRIPTER, *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=300)


class TestCli(unittest.TestCase):
    def test_help(self):
        r = run("--help")
        self.assertEqual(r.returncode, 0)
        for word in ("reorient", "loops", "move", "figures"):
            self.assertIn(word, r.stdout)
        r = run("reorient", "--help")
        for opt in ("--by", "--to", "--shape", "--model", "--method", "--margin", "--max-velocity",
                    "--max-acceleration", "--start", "--out", "--png", "--knot-tolerance", "--k-override"):
            self.assertIn(opt, r.stdout)

    def test_reorient_yaml_png_and_bag(self):
        with tempfile.TemporaryDirectory() as d:
            r = run("reorient", "--by", "0.5", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(d, "script.yaml")) as f:
                s = yaml.safe_load(f)
            self.assertTrue(os.path.getsize(os.path.join(d, "script.png")) > 1000)
            self.assertEqual(s["trajectory"]["joint_names"], ["arm1_joint", "arm2_joint"])
            self.assertAlmostEqual(s["predicted_final_psi3"], 0.5, places=9)
            self.assertAlmostEqual(s["predicted_psi3"][-1], 0.5, places=9)
            self.assertEqual(s["model"], "pinned")
            self.assertGreaterEqual(s["loop_count"], 1)
            r = run("reorient", "--to", "-3.14159", "--shape", "2", "4", "--model", "free", "--out", "r.bag", "--no-png", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            import rosbag

            with rosbag.Bag(os.path.join(d, "r.bag")) as bag:
                msgs = [m for _, m, _ in bag.read_messages()]
            self.assertEqual(len(msgs), 1)
            import math

            self.assertAlmostEqual(math.remainder(msgs[0].predicted_final_psi3 + 3.14159, 2 * math.pi), 0.0, places=9)
            self.assertAlmostEqual(msgs[0].target_psi3, msgs[0].predicted_final_psi3, places=9)
            self.assertEqual(msgs[0].model, "free")
            r = run("move", "--shape", "2", "4", "--out", "m.yaml", "--no-png", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            r = run("loops", "--count", "2", "--phase", "-0.1", "--out", "l.yaml", "--no-png", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)

    def test_bad_input(self):
        with tempfile.TemporaryDirectory() as d:
            r = run("reorient", "--by", "nan", cwd=d)
            self.assertEqual(r.returncode, 2)
            self.assertIn("nan", r.stderr)
            r = run("move", "--shape", "0.5", "3", cwd=d)
            self.assertEqual(r.returncode, 2)
            self.assertIn("0.5", r.stderr)
            self.assertIn("0.898", r.stderr)
            r = run("reorient", "--by", "1", "--margin", "5", cwd=d)
            self.assertEqual(r.returncode, 2)
            self.assertIn("margin", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "script.yaml")))


if __name__ == "__main__":
    unittest.main()
