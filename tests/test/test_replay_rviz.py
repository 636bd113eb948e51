#!/usr/bin/env python3
"""rostest: rviz (package config) under Xvfb shows the replayed robot in a screenshot.

Robot pixels are found by colour: the arms' material is (0.9, 0.3, 0.2), the weights' brass
(0.85, 0.65, 0.15); under rviz's lighting their hue survives. The screenshot is kept in
$ROS_HOME/replay_rviz.png for a person to look at.
"""

import os
import random
import subprocess
import tempfile
import time
import unittest

import rospkg
import rospy
import rostest


def robot_pixels(png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg

    img = mpimg.imread(png)[..., :3].astype(float)
    if img.max() <= 1.0:
        img *= 255.0
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    arm = (r > 110) & (g < 0.55 * r) & (b < 0.45 * r)
    brass = (r > 110) & (g > 0.55 * r) & (g < 0.9 * r) & (b < 0.35 * r)
    return int(arm.sum()), int(brass.sum())


class ReplayRviz(unittest.TestCase):
    def setUp(self):
        self.procs = []

    def tearDown(self):
        for p in reversed(self.procs):
            p.terminate()
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()

    def start_xvfb(self):
        """Start Xvfb on a free display; retried, since other X servers may race for one."""
        rng = random.Random(os.getpid())
        errors = []
        for _ in range(8):
            n = rng.randrange(100, 900)
            if os.path.exists(f"/tmp/.X{n}-lock") or os.path.exists(f"/tmp/.X11-unix/X{n}"):
                continue
            xvfb = subprocess.Popen(
                ["Xvfb", f":{n}", "-screen", "0", "1000x700x24", "-nolisten", "tcp"],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.PIPE,
            )
            deadline = time.time() + 15
            while time.time() < deadline and xvfb.poll() is None:
                if os.path.exists(f"/tmp/.X11-unix/X{n}"):
                    self.procs.append(xvfb)
                    return f":{n}"
                time.sleep(0.1)
            xvfb.kill()
            errors.append(f":{n}: {xvfb.communicate()[1].decode(errors='replace')[-300:]}")
        self.fail("could not start Xvfb: " + " | ".join(errors))

    def screenshot(self, display, out):
        env = dict(os.environ, DISPLAY=display)
        for _ in range(10):  # the server may still be starting up
            p = subprocess.run(["xwd", "-root", "-silent"], env=env, capture_output=True)
            if p.returncode == 0:
                break
            time.sleep(0.5)
        self.assertEqual(
            p.returncode,
            0,
            f"xwd on {display} failed: {p.stderr.decode(errors='replace')}"
            f" (Xvfb {'exited with ' + str(self.procs[0].poll()) if self.procs[0].poll() is not None else 'running'})",
        )
        c = subprocess.run(["/usr/bin/convert", "xwd:-", out], input=p.stdout, capture_output=True)
        self.assertEqual(c.returncode, 0, f"convert failed: {c.stderr.decode(errors='replace')}")

    def test_robot_visible(self):
        rospy.init_node("test_replay_rviz")
        display = self.start_xvfb()
        tmp = tempfile.mkdtemp()
        blank = os.path.join(tmp, "blank.png")
        self.screenshot(display, blank)
        self.assertEqual(robot_pixels(blank), (0, 0), "blank screen already has robot-coloured pixels")
        # ~rviz_package / ~rviz_config: whose config to show (default skater_description's)
        pkg = rospy.get_param("~rviz_package", "skater_description")
        cfg = os.path.join(rospkg.RosPack().get_path(pkg), "rviz", rospy.get_param("~rviz_config", "skater.rviz"))
        rviz = subprocess.Popen(
            ["rosrun", "rviz", "rviz", "-d", cfg, "__name:=rviz_under_test"],
            env=dict(os.environ, DISPLAY=display),
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        self.procs.append(rviz)
        shot = os.path.join(os.environ.get("ROS_HOME", tmp), f"replay_rviz_{pkg}.png")
        arm = brass = 0
        deadline = time.time() + 80
        while time.time() < deadline:
            time.sleep(2.0)
            self.assertIsNone(rviz.poll(), "rviz exited")
            self.screenshot(display, shot)
            arm, brass = robot_pixels(shot)
            if arm > 400 and brass > 50:
                break
        self.assertGreater(arm, 400, f"too few arm pixels in {shot}")
        self.assertGreater(brass, 50, f"too few brass pixels in {shot}")


if __name__ == "__main__":
    rostest.rosrun("skater_tests", "test_replay_rviz", ReplayRviz)
