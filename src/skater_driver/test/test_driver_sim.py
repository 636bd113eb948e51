#!/usr/bin/env python3
"""rostest: skater_driver against skater_sim in lockstep over UDP (issue #6 "Must show").

Move and hold within a stated error; a script followed with a stated RMS error and saved with no
sample missing; a rejected script causing no motion; e-stop and injected faults zeroing the motors
in the cycle they latch, latching, and resetting only once the cause is gone; calibration
recovering the simulator's potentiometer gain/offset errors. Each test starts from a known state
(simulator reset, driver reset, hold), so the order does not matter.
"""

import math
import os
import tempfile
import time
import unittest

import actionlib
import rosbag
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState
from actionlib_msgs.msg import GoalStatus
from skater_msgs.msg import (
    ControllerState,
    FollowScriptAction,
    FollowScriptGoal,
    JointScript,
    ScriptProgress,
    SimGroundTruth,
)
from std_srvs.srv import Trigger
from skater_msgs.srv import (
    DriverCalibrate,
    DriverGetState,
    DriverLoadScript,
    DriverMove,
    DriverRunScript,
    DriverSaveData,
    SimInjectFault,
    SimReset,
)
from trajectory_msgs.msg import JointTrajectoryPoint

D = "/skater_driver/"
ADC_MAX = 4095.0
# [rad] stated: |q - target| while holding, measured by the driver, max over 1 s: the quiet hold's
# 4 mrad band on the low-passed angle + the pots' noise (0.6 count rms + the 1.45 mrad count: about
# 3.5 mrad at most over 2500 samples).
HOLD_ERROR = 8e-3
SCRIPT_RMS = 0.01  # [rad] stated: RMS tracking error of the test script (1 Hz loops, 0.5 rad)
FAULT_ESTOP, FAULT_BOX, FAULT_POT, FAULT_MISSING = 1 << 8, 1 << 6, 1 << 2, 1 << 0


def srv(name, typ):
    rospy.wait_for_service(name, timeout=30.0)
    return rospy.ServiceProxy(name, typ)


class DriverSimTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_driver_sim")
        cls.move = srv(D + "move", DriverMove)
        cls.state = srv(D + "get_state", DriverGetState)
        cls.estop = srv(D + "estop", Trigger)
        cls.reset = srv(D + "reset", Trigger)
        cls.hold = srv(D + "hold", Trigger)
        cls.disable = srv(D + "disable", Trigger)
        cls.abort = srv(D + "abort", Trigger)
        cls.load = srv(D + "load_script", DriverLoadScript)
        cls.run_script = srv(D + "run_script", DriverRunScript)
        cls.save = srv(D + "save_data", DriverSaveData)
        cls.calibrate = srv(D + "calibrate", DriverCalibrate)
        cls.sim_reset = srv("/sim/reset", SimReset)
        cls.sim_fault = srv("/sim/inject_fault", SimInjectFault)
        cls.follow = actionlib.SimpleActionClient(D + "follow_script", FollowScriptAction)
        assert cls.follow.wait_for_server(rospy.Duration(30.0)), "no " + D + "follow_script action"
        cls.truth = None
        cls.progress = None
        rospy.Subscriber("/sim/ground_truth", SimGroundTruth, cls._on_truth)
        rospy.Subscriber(D + "script_progress", ScriptProgress, cls._on_progress)
        cls.tmp = tempfile.mkdtemp(prefix="skater_driver_rostest_")
        deadline = time.time() + 30
        while time.time() < deadline and not cls.state().cycles:
            time.sleep(0.1)

    @classmethod
    def _on_truth(cls, m):
        cls.truth = m

    @classmethod
    def _on_progress(cls, m):
        cls.progress = m

    def setUp(self):
        self.sim_fault()  # all injections off
        self.disable()
        self.assertTrue(self.sim_reset(psi1=2.4, psi2=3.6).success)
        time.sleep(0.3)
        r = self.reset()
        self.assertTrue(r.success, r.message)
        self.assert_cleared()
        self.assertTrue(self.hold().success)
        r = self.move(target=(2.5, 3.5), duration=0.8, wait=True)  # a known start for every test
        self.assertTrue(r.success, r.message)
        time.sleep(0.2)

    def saved(self, last_seconds=0.0):
        bag = os.path.join(self.tmp, "%s_%d.bag" % (self.id().split(".")[-1], int(time.time() * 1e3)))
        r = self.save(bag_path=bag, last_seconds=last_seconds)
        self.assertTrue(r.success, r.message)
        with rosbag.Bag(r.bag_file) as b:
            rows = [m for _, m, _ in b.read_messages(topics=["/skater_driver/samples"])]
        return r, rows

    def assert_cleared(self, timeout=1.0):
        """After an accepted reset the state shows no fault: get_state reads the loop's last
        published snapshot, which can be one cycle older than the reset's answer, so poll."""
        deadline = time.time() + timeout
        while time.time() < deadline and self.state().faults != 0:
            time.sleep(0.01)
        self.assertEqual(self.state().faults, 0, "faults %s after an accepted reset" % self.state().fault_names)

    def wait_progress(self, script_id, state, min_elapsed=0.0, timeout=60.0):
        """Until the progress of run `script_id` is in `state` with at least `min_elapsed` s of it
        (a state of the run, polled; the caller asserts what it found)."""
        deadline = time.time() + timeout
        while time.time() < deadline and not (
            self.progress
            and self.progress.script_id == script_id
            and self.progress.state == state
            and self.progress.elapsed >= min_elapsed
        ):
            time.sleep(0.005)

    def wait_fault(self, bit, timeout=20.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            s = self.state()
            if s.faults & bit:
                return s
            time.sleep(0.02)
        self.fail("fault bit %#x never latched (faults %s)" % (bit, self.state().fault_names))

    def assert_zeroed_in_latching_cycle(self, bit):
        _, rows = self.saved(last_seconds=20.0)
        # the last transition into the fault (the window may reach back into an earlier test)
        idx = next(
            (i for i in range(len(rows) - 1, 0, -1) if rows[i].faults & bit and not rows[i - 1].faults & bit), None
        )
        self.assertIsNotNone(idx, "no latching cycle in the saved window")
        self.assertEqual(rows[idx - 1].faults & bit, 0)
        self.assertEqual(tuple(rows[idx].dac), (0, 0), "motors not zeroed in the latching cycle")
        self.assertEqual(tuple(rows[idx].tau), (0.0, 0.0))
        for m in rows[idx:]:
            self.assertTrue(m.faults & bit, "fault did not stay latched")
            self.assertEqual(tuple(m.dac), (0, 0))
        return rows[idx - 1]

    # ------------------------------------------------------------------------------------------
    def test_topics_and_diagnostics(self):
        js = rospy.wait_for_message("/joint_states", JointState, timeout=10.0)
        self.assertEqual(list(js.name), ["arm1_joint", "arm2_joint", "free_joint"])
        self.assertEqual(len(js.position), 3)
        cs = rospy.wait_for_message(D + "controller_state", ControllerState, timeout=10.0)
        self.assertEqual(cs.mode, ControllerState.MODE_HOLD)
        names = set()
        verdict = None  # the loop status that carries the start-up scheduling check's verdict
        deadline = time.time() + 10
        while time.time() < deadline and not ({"loop", "can", "safety", "calibration"} <= names and verdict):
            d = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=10.0)
            for st in d.status:
                if st.name.startswith("skater_driver"):
                    names.add(st.name.split(": ")[-1])
                    if st.name.endswith("loop"):
                        values = {kv.key: kv.value for kv in st.values}
                        self.assertIn("wake latency p99 [us]", values)
                        self.assertIn("sched_fifo", values)
                        if values.get("scheduling check", "").startswith("scheduling check:"):
                            verdict = (st.level, st.message, values["scheduling check"])
        self.assertTrue({"loop", "can", "safety", "calibration"} <= names, names)
        # lockstep: the verdict says no real-time scheduling is needed, and the loop is no warning
        self.assertIsNotNone(verdict, "no scheduling check verdict on the loop's status")
        self.assertIn("scheduling check: lockstep", verdict[2])
        self.assertEqual(verdict[0], DiagnosticStatus.OK, verdict[1])

    def test_move_and_hold(self):
        target = (2.9, 3.1)
        r = self.move(target=target, duration=1.0, wait=True)
        self.assertTrue(r.success, r.message)
        time.sleep(0.5)
        _, rows = self.saved(last_seconds=1.0)
        self.assertGreater(len(rows), 2000)
        for j in range(2):
            err = max(abs(m.q[j] - target[j]) for m in rows)
            self.assertLess(err, HOLD_ERROR, "arm%d hold error %.4f rad" % (j + 1, err))
            self.assertEqual(set(m.mode for m in rows), {1})
        # and the simulator really is there (within the uncalibrated pot map error)
        self.assertLess(abs(self.truth.psi1 - target[0]), 0.1)
        self.assertLess(abs(self.truth.psi2 - target[1]), 0.1)

    def test_move_out_of_limits_rejected(self):
        r = self.move(target=(5.36, 3.0), duration=1.0, wait=True)
        self.assertFalse(r.success)
        self.assertIn("arm1_joint", r.message)
        self.assertIn("5.3200", r.message)

    def script(self, c1, c2, amp=0.5, seconds=3.0, f=1.0, bad_knot=None):
        js = JointScript()
        js.trajectory.joint_names = ["arm1_joint", "arm2_joint"]
        w = 2 * math.pi * f
        n = int(seconds / 0.01)
        for i in range(n + 1):
            t = i * 0.01
            env = math.sin(math.pi * t) ** 2 if t < 0.5 else 1.0
            denv = math.pi * math.sin(2 * math.pi * t) if t < 0.5 else 0.0
            ddenv = 2 * math.pi**2 * math.cos(2 * math.pi * t) if t < 0.5 else 0.0
            s, c = math.sin(w * t), math.cos(w * t)
            p = JointTrajectoryPoint()
            p.positions = [c1 + amp * env * s, c2 + amp * env * (c - 1)]
            p.velocities = [amp * (denv * s + env * w * c), amp * (denv * (c - 1) - env * w * s)]
            p.accelerations = [
                amp * (ddenv * s + 2 * denv * w * c - env * w * w * s),
                amp * (ddenv * (c - 1) - 2 * denv * w * s - env * w * w * c),
            ]
            p.time_from_start = rospy.Duration(t)
            js.trajectory.points.append(p)
        if bad_knot is not None:
            js.trajectory.points[bad_knot].positions[0] = 5.36
        js.method = "loops"
        return js

    def test_script_followed_and_saved_without_gaps(self):
        s = self.state()
        r = self.load(script=self.script(s.desired[0], s.desired[1]))
        self.assertTrue(r.success, r.message)
        self.assertAlmostEqual(r.duration, 3.0, places=6)
        self.assertTrue(self.run_script().success)
        self.wait_progress(r.script_id, ScriptProgress.STATE_DONE)
        self.assertEqual(self.progress.state, ScriptProgress.STATE_DONE, self.progress.message)
        rms = list(self.progress.rms_error)
        rospy.loginfo("script RMS tracking error %s rad, max %s", rms, list(self.progress.max_error))
        for j in range(2):
            self.assertLess(rms[j], SCRIPT_RMS)
        time.sleep(0.3)
        res, rows = self.saved()  # the last script run
        self.assertTrue(res.contiguous, res.message)
        self.assertEqual(res.samples, len(rows))
        self.assertLessEqual(abs(len(rows) - 3.0 * 2500), 2)
        cycles = [m.cycle for m in rows]
        self.assertEqual(cycles, list(range(cycles[0], cycles[0] + len(cycles))))
        with open(res.candump_file) as f:
            lines = [ln for ln in f if ln.strip()]
        self.assertEqual(len(lines), res.frames)
        self.assertGreaterEqual(res.frames, 2 * res.samples - 2)  # a command and its answer per cycle
        self.assertRegex(lines[0], r"^\(\d+\.\d{6}\) \S+ [0-9A-F]{3}#[0-9A-F]* [TR]$")  # candump -x direction
        self.assertEqual({ln.rsplit(" ", 1)[1].strip() for ln in lines}, {"T", "R"})

    def test_script_topic_is_run(self):
        pub = rospy.Publisher("/planner/script", JointScript, queue_size=1, latch=True)
        s = self.state()
        js = self.script(s.desired[0], s.desired[1], amp=0.3, seconds=1.5)
        js.header.stamp = rospy.Time.now()
        deadline = time.time() + 5
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        before = self.progress.script_id if self.progress else 0
        pub.publish(js)
        deadline = time.time() + 60
        while time.time() < deadline:
            p = self.progress
            if p and p.script_id > before and p.state == ScriptProgress.STATE_DONE:
                break
            time.sleep(0.02)
        self.assertGreater(self.progress.script_id, before, "the published script was not loaded")
        self.assertEqual(self.progress.state, ScriptProgress.STATE_DONE, self.progress.message)
        self.assertAlmostEqual(self.progress.duration, 1.5, places=6)
        pub.unregister()

    def follow_script(self, script, start_time=None, cancel_on_feedback=False):
        """Sends a FollowScript goal; returns (state, result, feedback list). With
        cancel_on_feedback, cancels the goal once its first feedback has arrived."""
        feedback = []
        goal = FollowScriptGoal(script=script)
        if start_time is not None:
            goal.start_time = start_time
        self.follow.send_goal(goal, feedback_cb=feedback.append)
        deadline = time.time() + 60
        while time.time() < deadline and not self.follow.wait_for_result(rospy.Duration(0.02)):
            if cancel_on_feedback and feedback:
                self.follow.cancel_goal()
                cancel_on_feedback = False
        return self.follow.get_state(), self.follow.get_result(), feedback

    def test_follow_script_action(self):
        s = self.state()
        state, res, fb = self.follow_script(self.script(s.desired[0], s.desired[1]))
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.message if res else "no result")
        self.assertTrue(res.success)
        self.assertAlmostEqual(res.duration, 3.0, places=6)
        # the last running record is within a cycle of the end (400 us)
        self.assertAlmostEqual(res.elapsed, res.duration, delta=4e-4 + 1e-9)
        for j in range(2):
            self.assertLess(res.rms_error[j], SCRIPT_RMS)
            self.assertGreaterEqual(res.max_error[j], res.rms_error[j])
        # feedback at ~progress_rate of wall time, the first at once (how many depends on how fast
        # the lockstep run goes): this script's, never going back
        self.assertTrue(fb, "no feedback")
        self.assertEqual({f.progress.script_id for f in fb}, {res.script_id})
        elapsed = [f.progress.elapsed for f in fb]
        self.assertEqual(elapsed, sorted(elapsed), "feedback's elapsed went backwards")

    def test_follow_script_refused_goal_causes_no_motion(self):
        s = self.state()
        t0 = (self.truth.psi1, self.truth.psi2)
        state, res, _ = self.follow_script(self.script(s.desired[0], s.desired[1], bad_knot=150))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertFalse(res.success)
        self.assertIn("knot 150", res.message)
        self.assertIn("arm1_joint", res.message)
        time.sleep(0.5)
        self.assertLess(abs(self.truth.psi1 - t0[0]), 3e-3)
        self.assertLess(abs(self.truth.psi2 - t0[1]), 3e-3)

    def test_follow_script_preempted_aborts_the_run(self):
        # a run that waits for its start time (a minute from now) is pending until cancelled,
        # however fast the lockstep clock goes
        s = self.state()
        start = rospy.Time.now() + rospy.Duration(60.0)
        state, res, fb = self.follow_script(
            self.script(s.desired[0], s.desired[1]), start_time=start, cancel_on_feedback=True
        )
        self.assertEqual(state, GoalStatus.PREEMPTED, res.message if res else "no result")
        self.assertFalse(res.success)
        self.assertIn("preempted: run aborted, holding", res.message)
        self.assertEqual(fb[0].progress.state, ScriptProgress.STATE_WAITING)
        self.assertEqual(res.elapsed, 0.0)
        deadline = time.time() + 1.0  # get_state reads the pump's latest record: poll
        while time.time() < deadline and self.state().mode != "hold":
            time.sleep(0.01)
        st = self.state()
        self.assertEqual(st.mode, "hold")
        self.assertEqual(st.script_state, "aborted")
        self.assertEqual(st.faults, 0, st.fault_names)

    def test_rejected_script_causes_no_motion(self):
        s = self.state()
        t0 = (self.truth.psi1, self.truth.psi2)
        r = self.load(script=self.script(s.desired[0], s.desired[1], bad_knot=150))
        self.assertFalse(r.success)
        self.assertIn("knot 150", r.message)
        self.assertIn("arm1_joint", r.message)
        r = self.load(script=self.script(s.desired[0] + 0.3, s.desired[1]))
        self.assertFalse(r.success)
        self.assertIn("start", r.message)
        short = self.script(s.desired[0], s.desired[1])
        short.trajectory.points[3].velocities = [0.0]  # one velocity row of the wrong length
        r = self.load(script=short)
        self.assertFalse(r.success, "a short velocity row must be refused, not all velocities dropped")
        self.assertIn("velocities[3] has 1 values", r.message)
        self.assertFalse(self.run_script().success)  # nothing loaded
        time.sleep(0.5)
        self.assertLess(abs(self.truth.psi1 - t0[0]), 3e-3)
        self.assertLess(abs(self.truth.psi2 - t0[1]), 3e-3)

    def test_estop_zeroes_within_one_cycle_and_latches(self):
        # The e-stop comes while a long script drives both arms round 1 Hz circles (counts far from
        # zero in every cycle), a second after it started: the lockstep runs as fast as the machine
        # lets it, so a short move (or a wall-clock sleep) could be over before the e-stop, and in
        # the quiet hold after it the motor commands may round to zero counts.
        s = self.state()
        r = self.load(script=self.script(s.desired[0], s.desired[1], amp=0.25, seconds=60.0))
        self.assertTrue(r.success, r.message)
        self.assertTrue(self.run_script().success)
        self.wait_progress(r.script_id, ScriptProgress.STATE_RUNNING, min_elapsed=1.0)
        self.assertEqual(self.progress.state, ScriptProgress.STATE_RUNNING, self.progress.message)
        self.assertTrue(self.estop().success)
        st = self.wait_fault(FAULT_ESTOP)
        self.assertIn("estop", st.fault_names)
        before = self.assert_zeroed_in_latching_cycle(FAULT_ESTOP)
        self.assertEqual(before.mode, ControllerState.MODE_SCRIPT, "the script had ended before the e-stop")
        self.assertNotEqual(tuple(before.dac), (0, 0))  # the motors were driven the cycle before
        self.assertFalse(self.move(target=(2.5, 3.5), duration=1.0, wait=False).success)
        time.sleep(0.3)
        self.assertFalse(self.truth.motors_enabled)
        r = self.reset()
        self.assertTrue(r.success, r.message)
        self.assert_cleared()

    def check_injected(self, bit, inject, clear, persistent=True):
        inject()
        self.wait_fault(bit)
        self.assert_zeroed_in_latching_cycle(bit)
        if persistent:  # a condition (not a one-shot event): reset must be refused while it lasts
            r = self.reset()
            self.assertFalse(r.success, "reset accepted while the cause is present")
            self.assertNotEqual(self.state().faults & bit, 0)
        clear()
        time.sleep(0.3)
        r = self.reset()
        self.assertTrue(r.success, r.message)
        self.assert_cleared()

    def test_injected_pot_disconnect(self):
        self.check_injected(
            FAULT_POT,
            lambda: self.sim_fault(pot2=SimInjectFault._request_class.POT_DISCONNECTED),
            lambda: self.sim_fault(),
        )

    def test_injected_missing_frames(self):
        self.check_injected(FAULT_MISSING, lambda: self.sim_fault(drop_tx=1.0), lambda: self.sim_fault())

    def test_injected_box_estop_button(self):
        # the button press is a one-shot event latched in the box: reset clears it (clear_fault)
        self.check_injected(FAULT_BOX, lambda: self.sim_fault(estop_button=True), lambda: None, persistent=False)

    def test_calibration_recovers_pot_errors(self):
        r = self.calibrate(file=os.path.join(self.tmp, "cal.yaml"))
        self.assertTrue(r.success, r.message)
        for j in range(2):
            p = "/sim/sensors/pot%d/" % (j + 1)
            ge, oe = rospy.get_param(p + "gain_error"), rospy.get_param(p + "offset_error")
            zero, rng = rospy.get_param(p + "zero_angle", 0.2), rospy.get_param(p + "range", 5.93)
            # the box: counts = (psi - zero) / range * ADC_MAX * (1 + ge) + oe
            gain = rng / (ADC_MAX * (1 + ge))
            offset = zero - oe * gain
            rospy.loginfo(
                "arm%d: fitted gain %.6g offset %.5f residual %.2g; true %.6g %.5f",
                j + 1,
                r.gain[j],
                r.offset[j],
                r.residual[j],
                gain,
                offset,
            )
            self.assertLess(abs(r.gain[j] / gain - 1), 2e-3)
            self.assertLess(abs(r.offset[j] - offset), 5e-3)
            self.assertLess(r.residual[j], 3e-3)
        self.assertTrue(os.path.exists(r.saved_to))
        self.assertTrue(self.state().calibrated)
        # with the calibration the true angle matches the target closely
        self.reset()
        self.hold()
        self.assertTrue(self.move(target=(2.6, 3.4), duration=1.0, wait=True).success)
        time.sleep(0.5)
        self.assertLess(abs(self.truth.psi1 - 2.6), 5e-3)
        self.assertLess(abs(self.truth.psi2 - 3.4), 5e-3)


if __name__ == "__main__":
    rostest.rosrun("skater_driver", "driver_sim_udp", DriverSimTest)
