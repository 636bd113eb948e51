#!/usr/bin/env python3
"""rostest of the planner node's friction-aware option (~friction_source): the same request to a
geometric planner and to one with a free-joint friction model; the friction-aware script meets
the target under that model (simulated here, independently of the node), the geometric one does
not; a bad friction parameter stops the node with a message naming it."""

import math
import os
import subprocess
import sys
import unittest

import numpy as np
import rospy
import rostest
from skater_msgs.srv import PlanReorient, PlanReorientRequest

from skater_description.model import inertia_coefficients, load_rig
from skater_planner.friction import BodyModel, FreeJointParams


def script_from_msg(msg):
    """A script view (duration, eval) of a JointScript's knots: cubic Hermite on positions and
    velocities (the driver's quintic also matches the accelerations; the knots are 1 ms apart)."""
    t = np.array([p.time_from_start.to_sec() for p in msg.trajectory.points])
    pos = np.array([p.positions for p in msg.trajectory.points])
    vel = np.array([p.velocities for p in msg.trajectory.points])

    class S:
        duration = float(t[-1])

        @staticmethod
        def eval(tt):
            tt = np.clip(np.atleast_1d(tt), 0.0, t[-1])
            i = np.clip(np.searchsorted(t, tt, side="right") - 1, 0, len(t) - 2)
            h = t[i + 1] - t[i]
            s = (tt - t[i]) / h
            h00, h10, h01, h11 = (1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2, s * s * (3 - 2 * s), s * s * (s - 1)
            p = np.array(
                [
                    h00 * pos[i, j] + h10 * h * vel[i, j] + h01 * pos[i + 1, j] + h11 * h * vel[i + 1, j]
                    for j in range(2)
                ]
            )
            d00, d10, d01, d11 = 6 * s * s - 6 * s, 3 * s * s - 4 * s + 1, -6 * s * s + 6 * s, 3 * s * s - 2 * s
            v = np.array(
                [(d00 * pos[i, j] + d01 * pos[i + 1, j]) / h + d10 * vel[i, j] + d11 * vel[i + 1, j] for j in range(2)]
            )
            return p, v, np.zeros_like(p)

    return S()


class TestPlannerFriction(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_planner_friction")
        for n in ("planner", "planner_fa"):
            rospy.wait_for_service(n + "/plan_reorient", 120)
        cls.geo = rospy.ServiceProxy("planner/plan_reorient", PlanReorient)
        cls.fa = rospy.ServiceProxy("planner_fa/plan_reorient", PlanReorient)
        rig = load_rig(rospy.get_param("robot_description"))
        params = FreeJointParams.from_mapping(rospy.get_param("~friction"))
        cls.body = BodyModel(inertia_coefficients(rig, "pinned"), rig, params, step=1e-4)

    def test_friction_aware_script_meets_the_target_under_the_model(self):
        for start, delta in (([3.1, 3.1, 0.2], math.pi / 2), ([3.1, 3.1, -1.0], 0.006)):
            req = PlanReorientRequest(
                target_mode=PlanReorientRequest.RELATIVE, target_psi3=delta, use_start_state=True, start_state=start
            )
            g, f = self.geo(req), self.fa(req)
            self.assertTrue(g.success and f.success, g.message + f.message)
            self.assertEqual(g.script.model, "pinned")
            self.assertEqual(f.script.model, "pinned+friction")
            goal = start[2] + delta
            self.assertAlmostEqual(f.script.target_psi3, goal, places=9)
            self.assertLess(abs(f.script.predicted_final_psi3 - goal), 1e-4)
            self.assertAlmostEqual(g.script.predicted_final_psi3, goal, places=9)  # its geometric prediction
            sim_f = self.body.simulate(script_from_msg(f.script), start[2]).final_psi3
            sim_g = self.body.simulate(script_from_msg(g.script), start[2]).final_psi3
            print(
                f"delta {delta:+.4f}: friction model gives {sim_f - goal:+.2e} rad (friction-aware script), "
                f"{sim_g - goal:+.2e} rad (geometric script)"
            )
            self.assertLess(abs(sim_f - goal), 2e-4)
            self.assertGreater(abs(sim_g - goal), 2e-3)
            # the knots carry the friction-aware prediction
            self.assertEqual(len(f.script.predicted_psi3), len(f.script.trajectory.points))
            self.assertAlmostEqual(f.script.predicted_psi3[0], start[2], places=9)

    def test_bad_friction_parameter_stops_the_node(self):
        env = dict(os.environ)
        p = subprocess.run(
            [
                "rosrun",
                "skater_planner",
                "planner",
                "__name:=planner_bad",
                "_friction_source:=~friction",
                "_friction/free_joint/coulomb_torque:=-0.5",
                "_friction_wait:=5",
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=120,
            env=env,
        )
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("free_joint/coulomb_torque", p.stdout)
        self.assertIn("-0.5", p.stdout)
        p = subprocess.run(
            [
                "rosrun",
                "skater_planner",
                "planner",
                "__name:=planner_none",
                "_friction_source:=/nowhere",
                "_friction_wait:=1",
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=120,
            env=env,
        )
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("/nowhere", p.stdout)


if __name__ == "__main__":
    rostest.rosrun("skater_planner", "planner_friction", TestPlannerFriction, sys.argv)
