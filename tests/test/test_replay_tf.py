#!/usr/bin/env python3
"""rostest: tf from a replayed bag equals the recorded joint states at sampled times."""
import math
import os
import sys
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
        # wait for the clock to run and collect a few seconds of tf
        deadline = rospy.get_rostime()
        wall_deadline = rospy.Time.from_sec(__import__("time").time() + 40)
        while rospy.get_rostime().to_sec() < T0 + 6.0:
            if rospy.Time.from_sec(__import__("time").time()) > wall_deadline:
                self.fail(f"sim clock did not reach {T0 + 6.0} s (now {rospy.get_rostime().to_sec()})")
            rospy.rostime.wallsleep(0.05)
        del deadline
        checked = 0
        for t in (1.0, 2.37, 3.5, 4.01, 5.0):  # bag-relative sample times (on recorded stamps)
            stamp = rospy.Time.from_sec(T0 + round(t * 100) / 100.0)
            p3, p1, p2 = trajectory(round(t * 100) / 100.0)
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
