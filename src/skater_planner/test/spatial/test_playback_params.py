#!/usr/bin/env python3
"""spatial_playback's parameters: PlaybackConfig validates every one (no ROS needed), and the
node itself turns a bad parameter into its FATAL message and exit 2, not a traceback (issue 16).
The node check starts a private rosmaster on a free loopback port; skipped (and says so) where
rosmaster is not installed."""

import os
import shutil
import socket
import subprocess
import sys
import time
import unittest

try:
    import skater_planner.spatial  # noqa: F401
except ImportError:  # source tree without a catkin build
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
from skater_planner.spatial.playback import PlaybackConfig  # noqa: E402
from skater_planner.spatial.so3 import SpatialError  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
NODE = os.path.normpath(os.path.join(HERE, "..", "..", "nodes", "spatial_playback"))


def getter(params):
    return lambda key, default: params.get(key, default)


class TestPlaybackConfig(unittest.TestCase):
    def test_defaults_and_values(self):
        c = PlaybackConfig.from_params(getter({}))
        self.assertEqual(c, PlaybackConfig())
        c = PlaybackConfig.from_params(getter({"~rate": 30, "~speedup": "2.5", "~loop": 0, "~seed": 4}))
        self.assertEqual((c.rate, c.speedup, c.loop, c.seed), (30.0, 2.5, False, 4))

    def test_bad_values_named(self):
        for key, value, words in (
            ("~rate", "abc", ("'~rate'", "'abc'", "not a number")),
            ("~rate", 0.5, ("'~rate'", "0.5", "[1, 1000]")),
            ("~rate", float("nan"), ("'~rate'", "nan")),
            ("~speedup", 0.0, ("'~speedup'", "(0, 1000]")),
            ("~speedup", [1], ("'~speedup'", "[1]")),
            ("~loop", "yes", ("'~loop'", "'yes'", "true or false")),
            ("~frame_id", "", ("'~frame_id'",)),
            ("~seed", 1.5, ("'~seed'", "1.5")),
            ("~trajectory", 3, ("'~trajectory'", "3")),
        ):
            with self.assertRaises(SpatialError) as cm:
                PlaybackConfig.from_params(getter({key: value}))
            for w in words:
                self.assertIn(w, str(cm.exception), (key, value))

    def test_resolved_prefix(self):
        with self.assertRaisesRegex(SpatialError, "'/spatial_playback/rate' = 'abc'"):
            PlaybackConfig.from_params(getter({"/spatial_playback/rate": "abc"}), prefix="/spatial_playback/")


@unittest.skipIf(shutil.which("rosmaster") is None, "rosmaster not installed: the node-level check needs a master")
class TestPlaybackNode(unittest.TestCase):
    def test_bad_rate_is_fatal_not_traceback(self):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        env = dict(
            os.environ,
            ROS_MASTER_URI=f"http://127.0.0.1:{port}",
            ROS_HOSTNAME="127.0.0.1",
            PATH="/usr/bin:" + os.environ.get("PATH", ""),
        )
        env.pop("ROS_IP", None)
        master = subprocess.Popen(
            ["rosmaster", "--core", "-p", str(port)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        try:
            deadline = time.monotonic() + 30.0
            while time.monotonic() < deadline:  # wait until the master listens
                try:
                    socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
                    break
                except OSError:
                    time.sleep(0.1)
            r = subprocess.run(
                [sys.executable, NODE, "_rate:=abc"], capture_output=True, text=True, env=env, timeout=60
            )
        finally:
            master.terminate()
            master.wait(timeout=10)
        out = r.stdout + r.stderr
        self.assertEqual(r.returncode, 2, out)
        self.assertIn("FATAL", out)
        self.assertIn("'/spatial_playback/rate' = 'abc' is not a number", out)
        self.assertNotIn("Traceback", out)


if __name__ == "__main__":
    unittest.main()
