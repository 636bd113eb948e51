#!/usr/bin/env python3
"""Every node answers --help without a master (issue 15, part 5): exit 0, a usage line and its
parameters, with ROS_MASTER_URI pointing at a port where no master runs (a node that tried to
register would hang until the timeout or fail, not exit 0 with its usage)."""

import os
import socket
import subprocess
import unittest

# (package, node, words its usage must mention: its parameters or options)
NODES = [
    ("skater_driver", "driver", ["~bus", "~clock", "~calibration_file"]),
    ("skater_sim", "sim", ["~mode", "~transport", "~seed"]),
    ("skater_driver", "monitor", ["--ns", "hold", "disable"]),
    ("skater_planner", "planner", ["~method", "~max_velocity", "~friction_source"]),
    ("skater_planner", "spatial_playback", ["~trajectory", "~rate"]),
    ("skater_bringup", "experiment", ["--steps", "--outdir"]),
    ("skater_bringup", "live_view", ["--rate"]),
    ("skater_bringup", "view_helpers", ["~script_topic", "~trail_radius"]),
    ("skater_bringup", "replay_guard", ["--nodes", "--topics", "--live-nodes"]),
]


def executable(pkg, node):
    """The node's executable in the devel space (CMAKE_PREFIX_PATH/lib/PKG/NODE)."""
    for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        p = os.path.join(d, "lib", pkg, node)
        if os.access(p, os.X_OK):
            return p
    raise AssertionError(f"{pkg}/{node} not found under CMAKE_PREFIX_PATH/lib (build the workspace)")


def unused_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class TestNodeHelp(unittest.TestCase):
    def test_help(self):
        env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{unused_port()}")
        problems = []
        for pkg, node, words in NODES:
            exe = executable(pkg, node)
            try:
                r = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=60, env=env)
            except subprocess.TimeoutExpired:
                problems.append(f"{pkg}/{node} --help did not exit within 60 s (waiting for a master?)")
                continue
            out = r.stdout + r.stderr
            if r.returncode != 0:
                problems.append(f"{pkg}/{node} --help exited {r.returncode}: {out[-300:]!r}")
            if "usage" not in out.lower():
                problems.append(f"{pkg}/{node} --help printed no usage: {out[:300]!r}")
            for w in words:
                if w not in out:
                    problems.append(f"{pkg}/{node} --help does not mention '{w}'")
        self.assertFalse(problems, "\n".join(problems))


if __name__ == "__main__":
    unittest.main()
