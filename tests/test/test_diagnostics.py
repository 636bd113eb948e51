#!/usr/bin/env python3
"""rostest (diagnostics.test): the driver's /diagnostics, grouped by skater_bringup's analyzers.

Every status the driver publishes appears under /Rig/Driver on /diagnostics_agg with the box as
its hardware id; an e-stop turns /Rig/Driver/safety to ERROR naming it, and a reset clears it;
`rosrun skater_bringup rosdiagnostic` prints the grouped statuses.
"""

import os
import subprocess
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from std_srvs.srv import Trigger

DRIVER_STATUSES = ("loop", "can", "safety", "calibration")


class DiagnosticsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_diagnostics")
        cls.latest = None
        rospy.Subscriber("/diagnostics_agg", DiagnosticArray, cls._on_agg)
        for s in ("estop", "reset"):
            rospy.wait_for_service("/skater_driver/" + s, timeout=60.0)
        cls.estop = rospy.ServiceProxy("/skater_driver/estop", Trigger)
        cls.reset = rospy.ServiceProxy("/skater_driver/reset", Trigger)

    @classmethod
    def _on_agg(cls, m):
        cls.latest = {s.name: s for s in m.status}

    def wait_for(self, pred, what, timeout=60.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.latest is not None and pred(self.latest):
                return self.latest
            time.sleep(0.05)
        self.fail(
            "%s: not seen on /diagnostics_agg within %.0f s; last: %s"
            % (what, timeout, self.latest and {k: (v.level, v.message) for k, v in self.latest.items()})
        )

    def test_grouped_under_rig_driver(self):
        names = ["/Rig/Driver/" + s for s in DRIVER_STATUSES]
        # the analyzer lists an expected status as stale ("Missing") until the driver publishes it
        agg = self.wait_for(
            lambda a: all(n in a and a[n].level != DiagnosticStatus.STALE for n in names),
            "every driver status under /Rig/Driver",
        )
        self.assertIn("/Rig/Driver", agg)
        self.assertIn("/Rig", agg)
        for n in names:
            self.assertTrue(agg[n].hardware_id.startswith("skater interface box on "), agg[n].hardware_id)
        loop = {kv.key: kv.value for kv in agg["/Rig/Driver/loop"].values}
        self.assertEqual(loop.get("mode"), "lockstep")
        self.assertGreater(int(loop["cycles"]), 0)
        self.assertFalse([k for k in agg if k.startswith("/Other")], "statuses no analyzer took: %s" % sorted(agg))

    def test_estop_shows_as_an_error_and_reset_clears_it(self):
        self.assertTrue(self.estop().success)
        safety = "/Rig/Driver/safety"

        def estop(a):
            s = a.get(safety)
            return s is not None and {kv.key: kv.value for kv in s.values}.get("estop") == "True"

        def shows_estop(a):
            return estop(a) and a[safety].level == DiagnosticStatus.ERROR and "e-stop" in a[safety].message

        agg = self.wait_for(shows_estop, "safety ERROR naming the e-stop")
        self.assertGreaterEqual(agg["/Rig/Driver"].level, DiagnosticStatus.ERROR, "the group takes its worst status")
        r = self.reset()
        self.assertTrue(r.success, r.message)
        self.wait_for(lambda a: safety in a and not estop(a) and "e-stop" not in a[safety].message, "no e-stop")

    def test_rosdiagnostic_prints_the_rig(self):
        self.wait_for(lambda a: a.get("/Rig/Driver/can", DiagnosticStatus(level=3)).level != 3, "the grouped statuses")
        out = subprocess.run(
            ["rosrun", "skater_bringup", "rosdiagnostic", "-l", "0", "--nocolor"],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            universal_newlines=True,
            timeout=60,
            env=dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", "")),
        ).stdout
        for s in DRIVER_STATUSES:
            self.assertIn("/Rig/Driver/" + s + " - ", out)


if __name__ == "__main__":
    rostest.rosrun("skater_tests", "diagnostics", DiagnosticsTest)
