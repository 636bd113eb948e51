#!/usr/bin/env python3
"""rostest: tf from a replayed bag equals the recorded joint states at sampled times."""

import math
import os
import sys
import time
import unittest

import rospy
import rostest
import tf2_ros

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
from make_replay_bag import T0, trajectory  # noqa: E402


def yaw(q):
    return 2 * math.atan2(q.z, q.w)


def wrap(a):
    return math.remainder(a, 2 * math.pi)


class ReplayTf(unittest.TestCase):
    def test_tf_matches_recorded_states(self):
        rospy.init_node("test_replay_tf")
        self.assertTrue(rospy.get_param("/use_sim_time"), "replay must set use_sim_time")
        buf = tf2_ros.Buffer(cache_time=rospy.Duration(120))
        tf2_ros.TransformListener(buf)
        # the bag may have been playing for a while before this node's listener came up (a loaded
        # machine): sample only after the first transform arrived
        t_wall = time.time() + 40
        while not buf.can_transform("world", "arm2", rospy.Time(0)):
            self.assertLess(time.time(), t_wall, "no tf from the replay within 40 s")
            rospy.rostime.wallsleep(0.05)
        t_first = buf.get_latest_common_time("world", "arm2").to_sec() - T0
        samples = [round((t_first + 0.5 + dt) * 100) / 100.0 for dt in (0.0, 1.37, 2.5, 3.01, 4.0)]
        while rospy.get_rostime().to_sec() < T0 + samples[-1] + 0.5:
            self.assertLess(time.time(), t_wall + 20, f"sim clock stuck at {rospy.get_rostime().to_sec()}")
            rospy.rostime.wallsleep(0.05)
        checked = 0
        for t in samples:  # bag-relative sample times, on recorded stamps
            stamp = rospy.Time.from_sec(T0 + t)
            p3, p1, p2 = trajectory(t)
            mid = buf.lookup_transform("world", "middle_body", stamp).transform
            a1 = buf.lookup_transform("middle_body", "arm1", stamp).transform
            a2 = buf.lookup_transform("middle_body", "arm2", stamp).transform
            self.assertAlmostEqual(wrap(yaw(mid.rotation) - p3), 0.0, delta=1e-6, msg=f"free joint at t={t}")
            self.assertAlmostEqual(wrap(yaw(a1.rotation) - p1), 0.0, delta=1e-6, msg=f"arm1 at t={t}")
            self.assertAlmostEqual(wrap(yaw(a2.rotation) - (p2 + math.pi)), 0.0, delta=1e-6, msg=f"arm2 at t={t}")
            checked += 1
        self.assertEqual(checked, 5)


if __name__ == "__main__":
    rostest.rosrun("skater_tests", "test_replay_tf", ReplayTf)
