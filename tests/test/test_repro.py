#!/usr/bin/env python3
"""Issue 13: a gated-lockstep experiment is a function of its inputs.

Runs the same short experiment (rig physics, seed 7, +0.5 rad closed loop, calibration) twice,
each against its own sim_rig.launch (gated:=true) on its own master and free ports: once on an
idle machine, once with two busy loops saturating both cores (started and stopped here). The
summaries must be identical (every number, bitwise: they are written with repr precision by
yaml), and so must the simulator's ground truth recorded in the bags: at every box cycle both
bags hold, the state is bitwise equal, and the last cycle and its state are the same. The one
documented exception: `rosbag record` can drop a few ground-truth messages when the scripts'
bursts of messages fill its queues (seen: 226 of 2641 in an idle run, none saturated), so the
two bags may hold different subsets of the same cycles; at least 80 % must be in both. Only the
paths of each run's files differ otherwise; wall-clock figures (timing.yaml) are not compared.
"""
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import yaml

EXPERIMENT = ["--steps", "0.5", "--max-corrections", "2", "--calibrate"]


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def free_udp_pair():
    ports = []
    while len(ports) < 2:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.bind(("127.0.0.1", 0))
            p = s.getsockname()[1]
        if p not in ports:
            ports.append(p)
    return ports


def kill_group(proc, sig=signal.SIGINT, wait=30.0):
    if proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, sig)
        proc.wait(timeout=wait)
    except (ProcessLookupError, subprocess.TimeoutExpired):
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()


def run_once(outdir, busy):
    """One experiment on its own master; returns (summary, {cycle: truth tuple})."""
    port = free_port()
    sim_port, drv_port = free_udp_pair()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_HOME=os.path.join(outdir, "ros_home"),
               PATH="/usr/bin:" + os.environ.get("PATH", ""))
    env.pop("ROS_NAMESPACE", None)
    os.makedirs(env["ROS_HOME"], exist_ok=True)
    loops = []
    if busy:  # both cores saturated for the whole run
        loops = [subprocess.Popen(["/usr/bin/python3", "-c", "while True: pass"], start_new_session=True)
                 for _ in range(max(2, os.cpu_count() or 2))]
    launch = subprocess.Popen(["roslaunch", "-p", str(port), "skater_bringup", "sim_rig.launch", "mode:=rig",
                               "gated:=true", "seed:=7", f"sim_port:={sim_port}", f"driver_port:={drv_port}"],
                              env=env, stdout=open(os.path.join(outdir, "launch.log"), "w"),
                              stderr=subprocess.STDOUT, start_new_session=True)
    try:
        exp = subprocess.run(["rosrun", "skater_bringup", "experiment", "--outdir", outdir, *EXPERIMENT],
                             env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=1500)
    finally:
        kill_group(launch)
        for p in loops:
            kill_group(p, signal.SIGKILL, 5.0)
    print(exp.stdout[-3000:])
    if exp.returncode not in (0, 1):
        raise AssertionError(f"experiment exit {exp.returncode}:\n{exp.stdout[-3000:]}")
    with open(os.path.join(outdir, "summary.yaml")) as f:
        summary = yaml.safe_load(f)
    truth = {}
    with rosbag.Bag(summary["bag"]) as bag:
        for _, m, _ in bag.read_messages(topics=["/sim/ground_truth"]):
            truth[int(m.cycle)] = (m.psi1, m.psi2, m.psi3, m.psi1_dot, m.psi2_dot, m.psi3_dot,
                                   m.angular_momentum, m.energy, m.motors_enabled)
    return summary, truth


def comparable(summary):
    """The summary without the paths of this run's files."""
    s = dict(summary)
    for k in ("outdir", "bag", "candump"):
        s.pop(k, None)
    for st in s.get("steps", []):
        for sc in st.get("scripts", []):
            sc.pop("samples_bag", None)
    return s


class Reproducible(unittest.TestCase):
    def test_idle_and_saturated_runs_are_identical(self):
        base = tempfile.mkdtemp(prefix="skater_repro_")
        a_dir, b_dir = os.path.join(base, "idle"), os.path.join(base, "busy")
        os.makedirs(a_dir)
        os.makedirs(b_dir)
        t0 = time.monotonic()
        sa, ta = run_once(a_dir, busy=False)
        t1 = time.monotonic()
        sb, tb = run_once(b_dir, busy=True)
        t2 = time.monotonic()
        print(f"repro: idle run {t1 - t0:.1f} s, saturated run {t2 - t1:.1f} s of wall time")
        self.assertEqual(sa["clock"], "gated lockstep")
        self.assertEqual(yaml.safe_dump(comparable(sa)), yaml.safe_dump(comparable(sb)))
        self.assertGreater(len(ta), 100, "the bag holds the simulator's ground truth")
        common = sorted(set(ta) & set(tb))
        self.assertGreater(len(common), 0.8 * max(len(ta), len(tb)), "most cycles in both bags")
        for c in common:
            self.assertEqual(ta[c], tb[c], f"ground truth differs at box cycle {c}")
        self.assertEqual(max(ta), max(tb), "the last cycle")
        self.assertEqual(ta[max(ta)], tb[max(tb)], "the final state")
        print(f"repro: {len(common)} ground-truth cycles in both bags ({len(ta)}, {len(tb)}), all bitwise "
              "identical; summary identical")


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("skater_tests", "test_repro", Reproducible)
