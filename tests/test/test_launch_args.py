#!/usr/bin/env python3
"""Every shipped launch file documents its arguments (issue 15, part 5).

Runs `roslaunch --ros-args FILE` (no master needed) on each launch/*.launch of the workspace's
skater_* packages and checks that no argument is "undocumented" and that only the arguments that
truly have no default (the bag of a replay) are listed as required: roslaunch lists an argument
whose default is "" as required, so `calibration_file`/`friction_file` use `none` instead.
"""

import glob
import os
import re
import subprocess
import unittest

import rospkg

# (package, launch file) -> the arguments that must be given
REQUIRED = {
    ("skater_bringup", "replay.launch"): {"bag"},
    ("skater_description", "replay.launch"): {"bag"},
}


def launch_files():
    """[(package, path)] of every launch/*.launch of the skater_* packages (test files excluded)."""
    rp = rospkg.RosPack()
    out = []
    for pkg in sorted(p for p in rp.list() if p.startswith("skater_")):
        for f in sorted(glob.glob(os.path.join(rp.get_path(pkg), "launch", "*.launch"))):
            out.append((pkg, f))
    return out


def ros_args(path, env=None):
    """{'required': {name: doc}, 'optional': {name: (default, doc)}} from roslaunch --ros-args."""
    r = subprocess.run(["roslaunch", "--ros-args", path], capture_output=True, text=True, timeout=120, env=env)
    if r.returncode != 0:
        raise AssertionError(f"roslaunch --ros-args {path} exited {r.returncode}: {r.stdout}{r.stderr}")
    return parse_ros_args(r.stdout)


def parse_ros_args(text):
    """Parses roslaunch's arg_dump output."""
    res = {"required": {}, "optional": {}}
    section = None
    for line in text.splitlines():
        if line.startswith("Required Arguments:"):
            section = "required"
        elif line.startswith("Optional Arguments:"):
            section = "optional"
        elif line.startswith("  ") and section == "required":
            name, _, doc = line.strip().partition(": ")
            res["required"][name] = doc
        elif line.startswith("  ") and section == "optional":
            m = re.match(r'\s+(\S+) \(default "(.*)"\): (.*)$', line)
            if not m:
                raise AssertionError(f"cannot parse roslaunch's line {line!r}")
            res["optional"][m.group(1)] = (m.group(2), m.group(3))
    return res


class TestLaunchArgs(unittest.TestCase):
    def test_parser(self):
        # the parser itself, on roslaunch's format (so a change of format fails here, not silently)
        p = parse_ros_args(
            'Required Arguments:\n  bag: undocumented\nOptional Arguments:\n  rate (default "1.0"): speed\n'
        )
        self.assertEqual(p["required"], {"bag": "undocumented"})
        self.assertEqual(p["optional"], {"rate": ("1.0", "speed")})

    def test_found_the_launch_files(self):
        names = {(pkg, os.path.basename(f)) for pkg, f in launch_files()}
        for must in [
            ("skater_bringup", "sim_rig.launch"),
            ("skater_bringup", "real_rig.launch"),
            ("skater_driver", "driver.launch"),
            ("skater_sim", "sim.launch"),
        ]:
            self.assertIn(must, names)

    def test_every_argument_documented_and_optional_ones_not_required(self):
        problems = []
        for pkg, f in launch_files():
            a = ros_args(f)
            name = os.path.basename(f)
            for arg, doc in a["required"].items():
                if doc == "undocumented":
                    problems.append(f"{pkg}/{name}: required argument '{arg}' is undocumented")
            for arg, (_, doc) in a["optional"].items():
                if doc == "undocumented":
                    problems.append(f"{pkg}/{name}: argument '{arg}' is undocumented")
            want = REQUIRED.get((pkg, name), set())
            for arg in set(a["required"]) - want:
                problems.append(f"{pkg}/{name}: argument '{arg}' is listed as required (it has an empty or no default)")
            for arg in want - set(a["required"]):
                problems.append(f"{pkg}/{name}: argument '{arg}' should be required")
        self.assertFalse(problems, "\n".join(problems))

    def test_files_have_defaults(self):
        rp = rospkg.RosPack()
        for pkg, name, arg in [
            ("skater_bringup", "real_rig.launch", "calibration_file"),
            ("skater_bringup", "real_rig.launch", "friction_file"),
            ("skater_bringup", "sim_rig.launch", "calibration_file"),
            ("skater_driver", "driver.launch", "calibration_file"),
        ]:
            a = ros_args(os.path.join(rp.get_path(pkg), "launch", name))
            self.assertIn(arg, a["optional"], f"{pkg}/{name}: '{arg}' has no default: {a}")

    def test_calibration_default_honours_ros_home(self):
        rp = rospkg.RosPack()
        for pkg, name in [("skater_bringup", "real_rig.launch"), ("skater_driver", "driver.launch")]:
            env = dict(os.environ, ROS_HOME="/nonexistent/ros_home_of_the_test")
            a = ros_args(os.path.join(rp.get_path(pkg), "launch", name), env=env)
            default = a["optional"]["calibration_file"][0]
            self.assertEqual(
                default,
                "/nonexistent/ros_home_of_the_test/skater_calibration.yaml",
                f"{pkg}/{name}: calibration_file default '{default}' with ROS_HOME set",
            )
            env.pop("ROS_HOME")
            a = ros_args(os.path.join(rp.get_path(pkg), "launch", name), env=env)
            default = a["optional"]["calibration_file"][0]
            self.assertEqual(
                default,
                os.path.join(os.environ["HOME"], ".ros", "skater_calibration.yaml"),
                f"{pkg}/{name}: calibration_file default '{default}' without ROS_HOME",
            )


if __name__ == "__main__":
    unittest.main()
