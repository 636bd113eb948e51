#!/usr/bin/env python3
"""Issue 13: a gated-lockstep experiment is a function of its inputs.

Runs the same short experiment (rig physics, seed 7, +0.5 rad closed loop, calibration) three
times, each against its own sim_rig.launch (gated:=true) on its own master and free ports: on an
idle machine and with two busy loops saturating both cores (started and stopped here), both with
the driver and the sim in one process (transport:=in_process, the lockstep default), and once
more idle on the UDP pair between two processes (transport:=udp). Compared with the first run:
- the summaries: identical (every number, bitwise: yaml writes them with repr precision);
- the driver's 2500 Hz samples of every script (save_data, merged into the bag as
  /skater_driver/samples; lossless, the experiment checks they are contiguous): the same cycles,
  each message byte for byte (stamps included: the gated clock's time) but for its last two
  fields, the loop's wall-clock timing (wake_latency_ns, compute_ns);
- the simulator's ground truth in the bags (/sim/ground_truth, every 50th cycle): bitwise equal
  at every cycle both bags hold. The one documented exception is which cycles they hold:
  `rosbag record` drops messages when its subscriber queue (100 per topic) overflows, i.e. when
  its process gets too little CPU for the rig's bursts (seen: 226 of 2641 idle on the UDP rig;
  more with two busy loops on the faster in-process rig), so the bags may hold different
  subsets of the same cycles; how many is printed, not bounded (it depends on the load, which is
  the point of the test).
Only the paths of each run's files differ otherwise; wall-clock figures (timing.yaml) are not
compared.
"""

import os
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # graph_tools beside this file
from graph_tools import free_tcp_port, free_udp_ports, kill_group

EXPERIMENT = ["--steps", "0.5", "--max-corrections", "2", "--calibrate"]


def run_once(outdir, busy, transport="in_process"):
    """One experiment on its own master; returns (summary, {cycle: truth tuple})."""
    port = free_tcp_port()
    sim_port, drv_port = free_udp_ports(2)
    env = dict(
        os.environ,
        ROS_MASTER_URI=f"http://127.0.0.1:{port}",
        ROS_HOME=os.path.join(outdir, "ros_home"),
        PATH="/usr/bin:" + os.environ.get("PATH", ""),
    )
    env.pop("ROS_NAMESPACE", None)
    os.makedirs(env["ROS_HOME"], exist_ok=True)
    loops = []
    if busy:  # both cores saturated for the whole run
        loops = [
            subprocess.Popen(["/usr/bin/python3", "-c", "while True: pass"], start_new_session=True)
            for _ in range(max(2, os.cpu_count() or 2))
        ]
    launch = subprocess.Popen(
        [
            "roslaunch",
            "-p",
            str(port),
            "skater_bringup",
            "sim_rig.launch",
            "mode:=rig",
            "gated:=true",
            "seed:=7",
            f"sim_port:={sim_port}",
            f"driver_port:={drv_port}",
            f"transport:={transport}",
        ],
        env=env,
        stdout=open(os.path.join(outdir, "launch.log"), "w"),
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        exp = subprocess.run(
            ["rosrun", "skater_bringup", "experiment", "--outdir", outdir, *EXPERIMENT],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=1500,
        )
    finally:
        kill_group(launch)
        for p in loops:
            kill_group(p, signal.SIGKILL, 5.0)
    print(exp.stdout[-3000:])
    if exp.returncode not in (0, 1):
        raise AssertionError(f"experiment exit {exp.returncode}:\n{exp.stdout[-3000:]}")
    with open(os.path.join(outdir, "summary.yaml")) as f:
        summary = yaml.safe_load(f)
    truth, samples = {}, {}
    with rosbag.Bag(summary["bag"]) as bag:
        for _, m, _ in bag.read_messages(topics=["/sim/ground_truth"]):
            truth[int(m.cycle)] = (
                m.psi1,
                m.psi2,
                m.psi3,
                m.psi1_dot,
                m.psi2_dot,
                m.psi3_dot,
                m.angular_momentum,
                m.energy,
                m.motors_enabled,
            )
        for _, raw, _ in bag.read_messages(topics=["/skater_driver/samples"], raw=True):
            # ControllerState ends with wake_latency_ns, compute_ns (uint32): the loop's wall-clock
            # timing, the one part of a sample that is not the run's; the rest byte for byte
            data = bytes(raw[1])
            samples[struct.unpack_from("<I", data, 0)[0]] = data[:-8]  # Header.seq = the driver's cycle
    return summary, truth, samples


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
        dirs = {k: os.path.join(base, k) for k in ("idle", "busy", "udp")}
        for d in dirs.values():
            os.makedirs(d)
        t0 = time.monotonic()
        sa, ta, da = run_once(dirs["idle"], busy=False)
        t1 = time.monotonic()
        sb, tb, db = run_once(dirs["busy"], busy=True)
        t2 = time.monotonic()
        su, tu, du = run_once(dirs["udp"], busy=False, transport="udp")
        t3 = time.monotonic()
        print(
            f"repro: idle run {t1 - t0:.1f} s, saturated run {t2 - t1:.1f} s, idle run over UDP {t3 - t2:.1f} s "
            "of wall time"
        )
        self.assertEqual(sa["clock"], "gated lockstep")
        self.assertGreater(len(ta), 100, "the bag holds the simulator's ground truth")
        scripts = sum(len(st["scripts"]) for st in sa["steps"])
        self.assertGreater(len(da), 2500 * scripts, "the bag holds the driver's samples of every script")
        for name, sx, tx, dx in (("saturated", sb, tb, db), ("UDP", su, tu, du)):
            self.assertEqual(yaml.safe_dump(comparable(sa)), yaml.safe_dump(comparable(sx)), f"summary, {name} run")
            self.assertEqual(sorted(da), sorted(dx), f"the driver's sampled cycles ({name} run)")
            for c in da:
                self.assertEqual(da[c], dx[c], f"the driver's sample of cycle {c} differs ({name} run)")
            common = sorted(set(ta) & set(tx))
            self.assertGreater(len(common), 0, f"ground-truth cycles in both bags ({name} run)")
            for c in common:
                self.assertEqual(ta[c], tx[c], f"ground truth differs at box cycle {c} ({name} run)")
            print(
                f"repro: {name} run: summary identical; {len(da)} driver samples, byte for byte identical; "
                f"{len(common)} ground-truth cycles in both bags (of {len(ta)} and {len(tx)}: rosbag record's "
                "drops), all bitwise identical"
            )


if __name__ == "__main__":
    import rosunit

    rosunit.unitrun("skater_tests", "test_repro", Reproducible)
