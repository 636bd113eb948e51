#!/usr/bin/env python3
"""rostest (joint_states_hz.test, real time): the start-up scheduling check on /diagnostics.

The driver's loop status carries the check's verdict ("scheduling check" value) once the loop's
first second has run, and its level follows the verdict: WARN naming the scheduling when the check
says the machine cannot hold the loop's rate. Which verdict a machine gets depends on its kernel and
load; the test asserts that the status agrees with the verdict, whichever it is.
"""

import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

PENDING = "measuring the first cycles"


class SchedulingDiagnosticsTest(unittest.TestCase):
    def test_loop_status_carries_the_verdict(self):
        rospy.init_node("test_scheduling_diagnostics")
        seen = None
        deadline = time.time() + 60.0
        while time.time() < deadline:
            d = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=30.0)
            for st in d.status:
                if st.name.startswith("skater_driver") and st.name.endswith(": loop"):
                    values = {kv.key: kv.value for kv in st.values}
                    self.assertIn("scheduling check", values, "loop status without the scheduling check")
                    text = values["scheduling check"]
                    if text != PENDING:
                        seen = (st.level, st.message, text)
            if seen:
                break
        self.assertIsNotNone(seen, "no scheduling check verdict on /diagnostics within 60 s")
        level, message, text = seen
        print("scheduling check on /diagnostics: level %d, %r; %s" % (level, message, text))
        self.assertTrue(text.startswith("scheduling check: "), text)
        self.assertFalse(text.startswith("scheduling check: lockstep"), text)  # the driver runs in real time
        if "cannot hold" in text:
            self.assertEqual(level, DiagnosticStatus.WARN, message)
            self.assertIn("scheduling cannot hold", message)
            self.assertIn("Fix: ", text)  # the verdict names the setting that fixes it
        else:
            self.assertIn("can hold", text)
            self.assertNotIn("scheduling", message)


if __name__ == "__main__":
    rostest.rosrun("skater_tests", "scheduling_diagnostics", SchedulingDiagnosticsTest)
