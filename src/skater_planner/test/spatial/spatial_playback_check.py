#!/usr/bin/env python3
"""rostest: spatial_playback + robot_state_publisher put Example Satellite 1 on tf consistently
with the published /joint_states (yaw-pitch-roll shoulder chain, r1 offset) and the attitude."""

import sys
import os
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from sensor_msgs.msg import JointState

try:
    import skater_planner.spatial  # noqa: F401
except ImportError:  # source tree without a catkin build
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
from skater_planner.spatial import appb  # noqa: E402
from skater_planner.spatial.io import rpy_matrix  # noqa: E402


def quat_matrix(q):
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


class TestPlaybackTf(unittest.TestCase):
    def test_tf_matches_joint_states(self):
        rospy.init_node("spatial_playback_check")
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        msgs = []
        rospy.Subscriber("/joint_states", JointState, msgs.append)
        deadline = rospy.Time.now() + rospy.Duration(30.0)
        checked = 0
        model = appb.example_satellite_1()
        while checked < 3 and rospy.Time.now() < deadline and not rospy.is_shutdown():
            rospy.sleep(0.3)
            if not msgs:
                continue
            js = msgs[-1]
            self.assertEqual(len(js.name), 6)
            try:
                tr = buf.lookup_transform("sat_body", "arm1_link", js.header.stamp, rospy.Duration(1.0))
                tw = buf.lookup_transform("world", "sat_body", js.header.stamp, rospy.Duration(1.0))
            except (tf2_ros.LookupException, tf2_ros.ExtrapolationException, tf2_ros.ConnectivityException):
                continue
            pos = dict(zip(js.name, js.position))
            S1 = rpy_matrix(pos["arm1_roll_joint"], pos["arm1_pitch_joint"], pos["arm1_yaw_joint"])
            self.assertLess(np.abs(quat_matrix(tr.transform.rotation) - S1).max(), 1e-6)
            t = tr.transform.translation
            self.assertLess(np.abs(np.array([t.x, t.y, t.z]) - model.r1).max(), 1e-9)
            R2 = quat_matrix(tw.transform.rotation)
            self.assertLess(np.abs(R2.T @ R2 - np.eye(3)).max(), 1e-6)
            checked += 1
        self.assertEqual(checked, 3, "no consistent tf/joint_states pairs within 30 s")


if __name__ == "__main__":
    rostest.rosrun("skater_planner", "spatial_playback_check", TestPlaybackTf)
