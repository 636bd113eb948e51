#!/usr/bin/env python3
"""rostest: the reorientation experiment end to end on the simulated rig in lockstep (seeded).

Runs `rosrun skater_bringup experiment` against sim_rig.launch (sim + driver + planner + rsp) and
checks, from its summary.yaml and its bag:
  ~check = open_loop:  memo-ideal physics, every step's open-loop error (simulator truth, and
                       the encoder within one count) < 1 % of |delta psi3|;
  ~check = closed_loop: rig physics, every step ends with |psi3 error| < 5 mrad (encoder and
                       truth) after at most 3 correction scripts, every script's knots inside
                       the joint limits;
and in both cases that the bag holds every recorded topic, every script and sample block its
summary lists (skater_bringup.analysis.missing_records), the driver's full-rate samples
without gaps in the cycle counter of each script, and that tf from the recorded /tf and
/tf_static at sampled /joint_states stamps equals those joint states (tf hygiene: no duplicate
stamps per frame pair).
With ~check = open_loop (the shorter suite) also a broken recording: a second, short experiment
whose recorder is killed (rosnode kill) after its first of three scripts; the experiment and
plot_experiment must both fail naming the last script's missing message.
"""

import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import rosbag
import rosnode
import rospy
import rostest
import yaml
from std_msgs.msg import String

from skater_bringup import analysis


def quat_yaw(q):
    return 2.0 * math.atan2(q.z, q.w)


def init_node():
    if not rospy.core.is_initialized():
        rospy.init_node("test_e2e", anonymous=True)


class E2E(unittest.TestCase):
    def test_experiment(self):
        init_node()
        check = rospy.get_param("~check")
        steps = [str(x) for x in rospy.get_param("~steps")]
        maxc = int(rospy.get_param("~max_corrections", 3))
        out = tempfile.mkdtemp(prefix="skater_e2e_")
        if not os.environ.get("SKATER_KEEP_E2E"):  # the bag is ~50 MB: keep it only when asked
            self.addCleanup(shutil.rmtree, out, True)
        cmd = [
            "rosrun",
            "skater_bringup",
            "experiment",
            "--outdir",
            out,
            "--calibrate",
            "--steps",
            *steps,
            "--max-corrections",
            str(maxc),
        ]
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=900)
        print(p.stdout)
        self.assertIn(p.returncode, (0, 1), "experiment failed to run:\n" + p.stdout[-3000:])
        with open(os.path.join(out, "summary.yaml")) as f:
            s = yaml.safe_load(f)
        self.assertEqual(len(s["steps"]), len(steps), "not every step ran")
        for st in s["steps"]:
            d = abs(st["delta"])
            for sc in st["scripts"]:
                self.assertTrue(sc["ok"], f"script failed: {sc['message']}")
                self.assertTrue(sc["within_limits"], f"script outside the joint limits: {sc['min_limit_distance']}")
            if check == "open_loop":
                o = st["scripts"][0]
                self.assertLess(
                    abs(o["true_error"]),
                    0.01 * d,
                    f"step {st['delta']}: open-loop error (truth) {o['true_error']:+.5f} rad >= 1 % of |delta|",
                )
                self.assertLess(abs(o["error"]), 0.01 * d + 2 * math.pi / 2000, f"step {st['delta']}: encoder error")
            else:
                # Issue 7's bound: |psi3 error| < 5 mrad within at most 3 correction scripts. The
                # runner stops at |encoder error| < its tolerance (3 mrad: encoder midpoint, so the
                # truth is within 3 + 1.6 mrad); the planner is friction-aware in rig mode.
                o = st["scripts"][0]
                final = st["final_true_error"]
                print(
                    f"step {st['delta']:+.4f}: open loop {o['true_error']:+.5f} rad (truth), final {final:+.5f} rad "
                    f"(truth), {st['final_error']:+.5f} rad (encoder) after {st['corrections']} corrections"
                )
                # (not st["converged"]: that is the runner's 3 mrad early stop; a step can end at
                # 1.5 counts = 4.7 mrad on the encoder after its corrections, inside the bound)
                self.assertLessEqual(st["corrections"], 3)  # the limit, whatever ~max_corrections says
                self.assertLess(
                    abs(st["final_error"]),
                    0.005,
                    f"step {st['delta']}: final error (encoder) "
                    f"{st['final_error']:+.5f} rad >= 5 mrad after {st['corrections']} corrections",
                )
                self.assertLess(
                    abs(final), 0.005, f"step {st['delta']}: final error (truth) {final:+.5f} rad >= 5 mrad"
                )
        self.check_bag(s["bag"])
        self.check_plots(s["bag"], out, check == "closed_loop" and bool(s.get("friction_model")))

    def check_plots(self, bag, out, friction):
        """plot_experiment on the recorded bag: the figures, and (friction-aware runs) the friction
        model re-run on the measured arm angles reproduces the simulator's change of psi3 per
        script (what is left of the open-loop error once the arms' tracking is taken out)."""
        p = subprocess.run(
            ["rosrun", "skater_bringup", "plot_experiment", bag, "--outdir", out],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=600,
        )
        print(p.stdout)
        self.assertEqual(p.returncode, 0, p.stdout[-2000:])
        for f in ("fig4_4_joints.png", "fig4_5_psi3.png", "tracking_error.png", "shape_path.png"):
            self.assertGreater(os.path.getsize(os.path.join(out, f)), 10000, f)
        if not friction:
            return
        lines = p.stdout.split("friction model on the measured arms")[1].split("\n\n")[0].splitlines()[1:]
        rows = [[float(x) for x in ln.split()] for ln in lines if ln.strip()]
        self.assertGreaterEqual(len(rows), 2)
        for script, truth, predicted, model, _, miss in rows:
            # the issue's 5 mrad (measured per seed: doc/results/README.md, "Friction model on the
            # recorded runs")
            self.assertLess(
                abs(miss),
                0.005,
                f"script {int(script)}: the friction model on the measured arms misses the truth by {miss:+.5f} rad",
            )
        self.check_identification(bag, out)
        # the first (+90 deg) script's open-loop error, where it exceeds the 5 mrad the model on the
        # measured arms is held to above, is the arms' tracking: the model on the measured arms
        # explains it, the prediction on the planned ones does not (the circles' +90 deg fell
        # short by more; the max-phase loops' need not: nothing to explain then)
        if abs(rows[0][4]) > 0.005:
            self.assertLess(abs(rows[0][5]), 0.5 * abs(rows[0][4]), f"script 1: {rows[0]}")
        else:
            print(
                f"script 1: open loop {rows[0][4] * 1e3:+.2f} mrad against the planned arms: within the model's "
                "5 mrad, no tracking shortfall to explain"
            )

    def check_identification(self, bag, out):
        """identify_friction on the recorded bag, from a prior with twice the friction torques,
        recovers the simulator's Coulomb torque (the one the summary recorded)."""
        with open(os.path.join(out, "summary.yaml")) as f:
            true = yaml.safe_load(f)["friction_model"]
        prior = dict(true)
        prior["free_joint/coulomb_torque"] *= 2.0
        prior["free_joint/static_torque"] *= 2.0
        pp, fit = os.path.join(out, "prior.yaml"), os.path.join(out, "fit.yaml")
        with open(pp, "w") as f:
            yaml.safe_dump(prior, f)
        p = subprocess.run(
            ["rosrun", "skater_bringup", "identify_friction", bag, "--prior", pp, "--out", fit],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=600,
        )
        print(p.stdout)
        self.assertEqual(p.returncode, 0, p.stdout[-2000:])
        with open(fit) as f:
            got = yaml.safe_load(f)
        # The identified ratio per seed is on the results page (doc/results/README.md, "Friction
        # model on the recorded runs"). The spread is the experiment's: near the true torque psi3
        # hardly changes with it, and the encoder resolves 3.1 mrad. Asserted: the fit leaves the
        # 2x prior for a band around the truth and explains the data better.
        ratio = got["free_joint/coulomb_torque"] / true["free_joint/coulomb_torque"]
        self.assertTrue(
            0.6 < ratio < 1.5,
            f"identified Coulomb torque {got['free_joint/coulomb_torque']:.4g} N m "
            f"vs the simulator's {true['free_joint/coulomb_torque']:.4g} N m (ratio {ratio:.2f})",
        )
        rms = float(p.stdout.split("rms residual ")[1].split(" mrad")[0])
        prior_rms = float(p.stdout.split(" mrad (prior ")[1].split(" mrad)")[0])
        self.assertLess(rms, 0.5 * prior_rms, "the fit should explain the run better than the prior")

    def test_recorder_killed(self):
        """(runs after test_experiment: the driver is calibrated) A recorder killed mid-run, once
        script 1 has run (three one-script steps): the experiment reports the incomplete bag
        (exit 3, naming the recorder's early exit and script 3's /planner/script message; script
        2's is planned right after the kill and may or may not make it; script 1's, recorded
        seconds before, must not be named), and plot_experiment refuses the bag naming the same."""
        init_node()
        if rospy.get_param("~check") != "open_loop":
            self.skipTest("the broken recording runs in the open-loop suite only")
        out = tempfile.mkdtemp(prefix="skater_e2e_broken_")
        if not os.environ.get("SKATER_KEEP_E2E"):
            self.addCleanup(shutil.rmtree, out, True)
        killed = []

        def on_log(m):  # after script 1 (its message long recorded), as script 2 is being planned
            if not killed and m.data.startswith("script 1 "):
                names = [n for n in rosnode.get_node_names() if n.startswith("/experiment_record_")]
                killed.extend(names or ["(none found)"])
                rosnode.kill_nodes(names)

        sub = rospy.Subscriber("/experiment/log", String, on_log, queue_size=20)
        self.addCleanup(sub.unregister)
        p = subprocess.run(
            [
                "rosrun",
                "skater_bringup",
                "experiment",
                "--outdir",
                out,
                "--no-home",
                "--steps",
                "0.3",
                "-0.3",
                "0.3",
                "--max-corrections",
                "0",
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=600,
        )
        print(p.stdout)
        self.assertEqual(len(killed), 1, f"the recorder was not found to kill: {killed}")
        self.assertNotEqual(killed[0], "(none found)", "no /experiment_record_* node while the experiment ran")
        self.assertEqual(p.returncode, 3, "the experiment should report the incomplete bag:\n" + p.stdout[-3000:])
        self.assertIn("the record is incomplete", p.stdout)
        self.assertIn(f"rosbag record (node {killed[0]}) stopped during the run", p.stdout)
        self.assertRegex(p.stdout, r"script 3 \(open, driver script_id \d+\): its /planner/script message")
        self.assertNotRegex(p.stdout, r"script 1 \(open, driver script_id \d+\): its /planner/script message")
        self.assertNotIn("samples (cycles", p.stdout, "the driver's samples are merged whatever the recorder did")
        with open(os.path.join(out, "summary.yaml")) as f:
            self.assertTrue(any("script 3" in m for m in yaml.safe_load(f)["record_missing"]))
        q = subprocess.run(
            ["rosrun", "skater_bringup", "plot_experiment", os.path.join(out, "experiment.bag"), "--outdir", out],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=600,
        )
        print(q.stdout)
        self.assertEqual(q.returncode, 3, "plot_experiment should refuse the incomplete bag:\n" + q.stdout[-2000:])
        self.assertRegex(q.stdout, r"script 3 \(open, driver script_id \d+\): its /planner/script message")
        self.assertFalse(os.path.exists(os.path.join(out, "fig4_5_psi3.png")))

    def check_bag(self, path):
        self.assertEqual(
            analysis.missing_records(analysis.index_bag(path)), [], "the bag lacks part of what its summary lists"
        )
        with rosbag.Bag(path) as bag:
            topics = bag.get_type_and_topic_info().topics
            for t in (
                "/joint_states",
                "/skater_driver/controller_state",
                "/planner/script",
                "/sim/ground_truth",
                "/tf",
                "/tf_static",
                "/diagnostics",
                "/skater_driver/samples",
                "/experiment/summary",
                "/planner/reorient/result",
            ):
                self.assertIn(t, topics, f"{t} missing from the bag")
            tf = {}
            statics = set()
            for topic, m, _ in bag.read_messages(topics=["/tf", "/tf_static"]):
                for tr in m.transforms:
                    if topic == "/tf_static":
                        statics.add(tr.child_frame_id)
                        continue
                    key = (tr.header.frame_id, tr.child_frame_id, tr.header.stamp.to_nsec())
                    self.assertNotIn(key, tf, f"duplicate tf stamp {key}")
                    tf[key] = quat_yaw(tr.transform.rotation)
            js = [
                (m.header.stamp.to_nsec(), dict(zip(m.name, m.position)))
                for _, m, _ in bag.read_messages(topics=["/joint_states"])
            ]
            cyc = [m.cycle for _, m, _ in bag.read_messages(topics=["/skater_driver/samples"])]
        self.assertIn("motor1", statics, "fixed frames must be on /tf_static")
        self.assertFalse({c for (_, c, _) in tf} & statics, "a static frame is also on /tf")
        self.assertGreater(len(js), 100)
        d = np.diff(np.array(cyc, dtype=np.int64))
        self.assertTrue(np.all(d != 0), "duplicate saved samples")
        self.assertLessEqual(int(np.sum(d != 1)), 40, "saved samples have gaps inside the scripts' windows")
        # tf at the stamps of the recorded joint states equals them (robot_state_publisher keeps a
        # queue of one, so not every state has its tf: compare where it has)
        n = 0
        for stamp, q in js:
            # arm2_joint's origin is turned by pi in the URDF (its psi = 0 points inward, -x)
            for parent, child, joint, off in (
                ("world", "middle_body", "free_joint", 0.0),
                ("middle_body", "arm1", "arm1_joint", 0.0),
                ("middle_body", "arm2", "arm2_joint", math.pi),
            ):
                yaw = tf.get((parent, child, stamp))
                if yaw is None:
                    continue
                n += 1
                self.assertAlmostEqual(
                    math.remainder(yaw - q[joint] - off, 2 * math.pi),
                    0.0,
                    places=9,
                    msg=f"{child} at {stamp} ns: tf yaw {yaw} vs joint state {q[joint]}",
                )
        self.assertGreater(n, 150, "too few joint states have their tf in the bag")


if __name__ == "__main__":
    rostest.rosrun("skater_tests", "test_e2e", E2E, sys.argv)
