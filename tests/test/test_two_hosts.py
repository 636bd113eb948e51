#!/usr/bin/env python3
"""The two-machine split of the README (issue 15, part 4), on two loopback addresses.

The rig host's half (`sim_rig.launch part:=rig`: the master, the sim and the driver in the /rig
manager) runs with ROS_IP=127.0.0.1, the operator's half (`sim_rig.launch part:=operator`: the
planner, robot_state_publisher, the ghost, view_helpers; then the experiment, which records the
bag) with ROS_IP=127.0.0.2, both with ROS_MASTER_URI=http://127.0.0.1:PORT (a free port). All of
127.0.0.0/8 is routed to lo on Linux; the test checks that lo carries 127.0.0.1/8 and that
127.0.0.2 can be bound, and skips saying so otherwise. A rospy node given ROS_IP=127.x binds its
XML-RPC and TCPROS servers to that address only (rosgraph.network.get_bind_address; roscpp
advertises the address and listens on all), so a client that used the other half's address
where it should have used its own would fail to connect.

Checks: the experiment (+0.5 rad, closed loop, calibration) exits 0, converged; the master's
lookupNode gives every rig node a URI on 127.0.0.1 and every operator node (the experiment and
its recorder too, looked up while they run) one on 127.0.0.2; the services' rosrpc URIs the
same; and the planner's bus info shows its /joint_states coming from the rig's /rig manager
(the driver nodelet's process) at 127.0.0.1.
"""

import os
import subprocess
import sys
import tempfile
import time
import unittest
import xmlrpc.client
from urllib.parse import urlparse

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # graph_tools beside this file
from graph_tools import Master, free_tcp_port, kill_group

RIG_IP, OPERATOR_IP = "127.0.0.1", "127.0.0.2"
RIG_NODES = ["/rig", "/sim", "/skater_driver"]
OPERATOR_NODES = ["/planner", "/robot_state_publisher", "/desired/robot_state_publisher", "/view_helpers"]
EXPERIMENT = ["--steps", "0.5", "--max-corrections", "2", "--calibrate"]


def loopback_ok():
    """'' if 127.0.0.2 is usable on lo, else why not."""
    r = subprocess.run(["ip", "-4", "addr", "show", "dev", "lo"], capture_output=True, text=True)
    if "inet 127.0.0.1/8" not in r.stdout:
        return f"lo does not carry 127.0.0.1/8 (ip addr: {r.stdout.strip() or r.stderr.strip()})"
    try:
        free_tcp_port(OPERATOR_IP)
    except OSError as e:
        return f"cannot bind {OPERATOR_IP}: {e}"
    return ""


def host_of(uri):
    return urlparse(uri).hostname


@unittest.skipIf(loopback_ok(), loopback_ok())
class TwoHosts(unittest.TestCase):
    def test_rig_and_operator_on_two_addresses(self):
        base = tempfile.mkdtemp(prefix="skater_two_hosts_")
        port = free_tcp_port()
        master_uri = f"http://{RIG_IP}:{port}"
        common = {k: v for k, v in os.environ.items() if k not in ("ROS_IP", "ROS_HOSTNAME", "ROS_NAMESPACE")}
        common.update(ROS_MASTER_URI=master_uri, PATH="/usr/bin:" + os.environ.get("PATH", ""))
        rig_env = dict(common, ROS_IP=RIG_IP, ROS_HOME=os.path.join(base, "rig_home"))
        op_env = dict(common, ROS_IP=OPERATOR_IP, ROS_HOME=os.path.join(base, "operator_home"))
        for e in (rig_env, op_env):
            os.makedirs(e["ROS_HOME"])
        logs = {k: open(os.path.join(base, k + ".log"), "w") for k in ("rig", "operator")}
        rig = subprocess.Popen(
            ["roslaunch", "-p", str(port), "skater_bringup", "sim_rig.launch", "part:=rig", "seed:=7"],
            env=rig_env,
            stdout=logs["rig"],
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        operator = exp = None
        master = Master(master_uri)
        seen = {}
        try:
            for _ in range(600):  # the operator's half needs the master (the rig host runs it)
                if master.call("getPid") is not None and "/skater_driver" in master.nodes():
                    break
                time.sleep(0.5)
            operator = subprocess.Popen(
                ["roslaunch", "skater_bringup", "sim_rig.launch", "part:=operator"],
                env=op_env,
                stdout=logs["operator"],
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
            exp = subprocess.Popen(
                ["rosrun", "skater_bringup", "experiment", "--outdir", os.path.join(base, "exp"), *EXPERIMENT],
                env=op_env,
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                text=True,
                start_new_session=True,
            )
            t_end = time.monotonic() + 1200  # a hang guard, not a threshold
            while exp.poll() is None and time.monotonic() < t_end:
                for n in master.nodes():  # the experiment's own nodes exist only while it runs
                    if n not in seen and (n == "/experiment" or n.startswith("/experiment_record_")):
                        seen[n] = master.call("lookupNode", n)
                time.sleep(0.5)
            out = exp.communicate(timeout=60)[0] if exp.poll() is not None else ""
            self.assertIsNotNone(exp.poll(), "the experiment did not finish")
            print(out[-2500:])
            self.assertEqual(exp.returncode, 0, "experiment exit status (0: converged)")
            with open(os.path.join(base, "exp", "summary.yaml")) as f:
                summary = yaml.safe_load(f)
            self.assertEqual(summary["clock"], "gated lockstep")
            self.assertTrue(all(st["converged"] for st in summary["steps"]))

            # the registered URIs, while both halves still run
            for n in RIG_NODES + OPERATOR_NODES:
                seen[n] = master.call("lookupNode", n)
            for n in RIG_NODES:
                self.assertIsNotNone(seen[n], f"{n} not registered")
                self.assertEqual(host_of(seen[n]), RIG_IP, f"{n} registered {seen[n]}")
            for n in OPERATOR_NODES + ["/experiment"]:
                self.assertIsNotNone(seen.get(n), f"{n} not registered (seen: {sorted(seen)})")
                self.assertEqual(host_of(seen[n]), OPERATOR_IP, f"{n} registered {seen[n]}")
            rec = [n for n in seen if n.startswith("/experiment_record_")]
            self.assertTrue(rec, "the experiment's recorder was not seen")
            for n in rec:
                self.assertEqual(host_of(seen[n]), OPERATOR_IP, f"{n} registered {seen[n]}")
            for srv, ip in (
                ("/skater_driver/advance", RIG_IP),
                ("/skater_driver/save_data", RIG_IP),
                ("/planner/plan_reorient", OPERATOR_IP),
            ):
                uri = master.call("lookupService", srv)
                self.assertIsNotNone(uri, f"service {srv} not registered")
                self.assertEqual(host_of(uri), ip, f"service {srv} at {uri}")
            # the planner's inbound /joint_states connection: from the driver on the rig's address
            code, _, bus = xmlrpc.client.ServerProxy(seen["/planner"]).getBusInfo("/test_two_hosts")
            self.assertEqual(code, 1)
            # (rospy: [id, peer, direction, transport, topic, connected, info]; an inbound
            # connection's peer is the publisher's XML-RPC URI: the /rig manager's, which runs the
            # driver nodelet; the kernel picks 127.0.0.1 as the source address of every loopback
            # connection, so the socket's own addresses in `info` say nothing)
            js = [c for c in bus if c[2] == "i" and c[4] == "/joint_states"]
            self.assertTrue(js, f"the planner has no inbound /joint_states connection: {bus}")
            rig_uris = {seen[n] for n in RIG_NODES}
            for c in js:
                self.assertIn(c[1], rig_uris, f"/joint_states connection {c}: not from a rig node {rig_uris}")
            print("two hosts: " + "; ".join(f"{n} {seen[n]}" for n in sorted(seen)))
        finally:
            for p in (exp, operator, rig):
                if p is not None:
                    kill_group(p)
            for f in logs.values():
                f.close()


if __name__ == "__main__":
    unittest.main()
