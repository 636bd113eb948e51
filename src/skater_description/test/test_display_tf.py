#!/usr/bin/env python3
"""rostest: display.launch publishes world -> middle_body -> arms at the expected positions."""

import math
import unittest

import rospy
import rostest
import tf2_ros
from sensor_msgs.msg import JointState

PSI1, PSI2, PSI3 = 2.1, 4.0, 0.7  # arm1, arm2, free joint [rad]
R, L = 0.125, 0.162  # free joint to arm pivot; arm pivot to weight's centre of mass [m]


def rot(a, x, y):
    return (math.cos(a) * x - math.sin(a) * y, math.sin(a) * x + math.cos(a) * y)


class DisplayTf(unittest.TestCase):
    def test_positions(self):
        rospy.init_node("test_display_tf")
        pub = rospy.Publisher("/joint_states", JointState, queue_size=1)
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        js = JointState(name=["free_joint", "arm1_joint", "arm2_joint"], position=[PSI3, PSI1, PSI2])
        deadline = rospy.Time.now() + rospy.Duration(30)
        got = None
        while not rospy.is_shutdown() and rospy.Time.now() < deadline:
            js.header.stamp = rospy.Time.now()
            pub.publish(js)
            try:
                got = {
                    f: buf.lookup_transform("world", f, rospy.Time(0))
                    for f in ("middle_body", "arm1", "arm2", "arm1_weight", "arm2_weight")
                }
                # wait until the transforms reflect our state, not an earlier one
                q = got["middle_body"].transform.rotation
                if abs(2 * math.atan2(q.z, q.w) - PSI3) < 1e-6:
                    break
            except (tf2_ros.LookupException, tf2_ros.ExtrapolationException, tf2_ros.ConnectivityException):
                pass
            rospy.sleep(0.05)
        self.assertIsNotNone(got, "no tf from world to the rig's links within 30 s")
        theta2 = PSI3
        # memo: theta1 = psi1 + psi3; arm 1 points inward (+x) at psi1 = 0
        p1 = rot(theta2, -R, 0.0)
        w1 = [a + b for a, b in zip(p1, rot(PSI1 + theta2, L, 0.0))]
        p2 = rot(theta2, R, 0.0)
        w2 = [a + b for a, b in zip(p2, rot(PSI2 + theta2, -L, 0.0))]  # arm 2 points to -x at home
        for frame, (x, y) in (
            ("middle_body", (0, 0)),
            ("arm1", p1),
            ("arm2", p2),
            ("arm1_weight", w1),
            ("arm2_weight", w2),
        ):
            t = got[frame].transform.translation
            self.assertAlmostEqual(t.x, x, delta=1e-6, msg=frame)
            self.assertAlmostEqual(t.y, y, delta=1e-6, msg=frame)
        q = got["arm1"].transform.rotation
        self.assertAlmostEqual(math.remainder(2 * math.atan2(q.z, q.w) - (PSI1 + PSI3), 2 * math.pi), 0, delta=1e-6)


if __name__ == "__main__":
    rostest.rosrun("skater_description", "test_display_tf", DisplayTf)
