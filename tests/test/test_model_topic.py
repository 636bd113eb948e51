#!/usr/bin/env python3
"""rostest: k_ij computed from /robot_description travel as skater_msgs/InertiaCoefficients."""
import unittest

import rospy
import rostest
from skater_description import model
from skater_msgs.msg import InertiaCoefficients


class ModelTopic(unittest.TestCase):
    def test_round_trip(self):
        rospy.init_node("test_model_topic")
        k = model.inertia_coefficients(model.load_rig(rospy.get_param("/robot_description")), "free")
        got = []
        rospy.Subscriber("k", InertiaCoefficients, got.append)
        pub = rospy.Publisher("k", InertiaCoefficients, queue_size=1, latch=True)
        pub.publish(InertiaCoefficients(mode="free", **k.as_dict()))
        deadline = rospy.Time.now() + rospy.Duration(20)
        while not got and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        self.assertTrue(got, "no message came back within 20 s")
        self.assertEqual(got[0].mode, "free")
        for key, v in k.as_dict().items():
            self.assertEqual(getattr(got[0], key), v)
        self.assertGreater(got[0].k13, 0.0)


if __name__ == "__main__":
    rostest.rosrun("skater_tests", "test_model_topic", ModelTopic)
