#!/usr/bin/env python3
"""rostest of the planner node: action goal in, script out (on a fake /joint_states rig),
the plan-only service, and refused bad goals that publish nothing."""

import math
import sys
import unittest

import actionlib
import rospy
import rostest
from skater_msgs.msg import JointScript, ReorientAction, ReorientGoal
from skater_msgs.srv import PlanReorient, PlanReorientRequest


class TestPlannerNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_planner_node")
        cls.scripts = []
        rospy.Subscriber("planner/script", JointScript, lambda m: cls.scripts.append(m))
        cls.client = actionlib.SimpleActionClient("planner/reorient", ReorientAction)
        assert cls.client.wait_for_server(rospy.Duration(60)), "no planner/reorient action server"
        rospy.wait_for_service("planner/plan_reorient", 60)
        cls.plan = rospy.ServiceProxy("planner/plan_reorient", PlanReorient)

    def test_1_service_plans_and_refuses(self):
        r = self.plan(
            PlanReorientRequest(
                target_mode=PlanReorientRequest.RELATIVE,
                target_psi3=0.4,
                use_start_state=True,
                start_state=[3.0, 3.0, 0.1],
            )
        )
        self.assertTrue(r.success, r.message)
        self.assertEqual(list(r.script.trajectory.joint_names), ["arm1_joint", "arm2_joint"])
        self.assertAlmostEqual(r.script.predicted_final_psi3, 0.5, places=9)
        self.assertEqual(len(r.script.predicted_psi3), len(r.script.trajectory.points))
        self.assertEqual(r.script.model, "pinned")
        bad = self.plan(PlanReorientRequest(target_psi3=0.4, has_target_shape=True, target_shape=[6.0, 3.0]))
        self.assertFalse(bad.success)
        self.assertIn("6", bad.message)
        self.assertIn("5.32", bad.message)
        nan = self.plan(PlanReorientRequest(target_psi3=float("nan")))
        self.assertFalse(nan.success)
        self.assertIn("nan", nan.message)
        rospy.sleep(0.5)
        self.assertEqual(self.scripts, [])  # planning only: nothing published

    def test_2_bad_goal_publishes_nothing(self):
        g = ReorientGoal(target_mode=ReorientGoal.ABSOLUTE, target_psi3=math.inf)
        self.client.send_goal(g)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30)))
        res = self.client.get_result()
        self.assertFalse(res.success)
        self.assertIn("inf", res.message)
        g = ReorientGoal(target_mode=ReorientGoal.RELATIVE, target_psi3=0.2, method="teleport")
        self.client.send_goal(g)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30)))
        self.assertIn("teleport", self.client.get_result().message)
        rospy.sleep(0.3)
        self.assertEqual(self.scripts, [])

    def test_3_goal_in_script_out_measured(self):
        feedback = []
        g = ReorientGoal(
            target_mode=ReorientGoal.RELATIVE, target_psi3=0.3, has_target_shape=True, target_shape=[2.5, 3.5]
        )
        self.client.send_goal(g, feedback_cb=lambda f: feedback.append(f))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120)))
        res = self.client.get_result()
        self.assertTrue(res.success, res.message)
        self.assertEqual(len(self.scripts), 1)
        s = self.scripts[0]
        self.assertEqual(list(s.trajectory.joint_names), ["arm1_joint", "arm2_joint"])
        self.assertAlmostEqual(s.target_psi3, 0.3, places=9)  # fake rig starts at psi3 = 0
        self.assertAlmostEqual(s.trajectory.points[-1].positions[0], 2.5, places=9)
        self.assertTrue(res.measured, res.message)
        self.assertLess(abs(res.error), 1e-3)  # the fake rig plays the predicted psi3
        self.assertGreater(len(feedback), 3)
        self.assertGreater(max(f.time_from_start for f in feedback), s.duration)


if __name__ == "__main__":
    rostest.rosrun("skater_planner", "test_planner_node", TestPlannerNode, sys.argv)
