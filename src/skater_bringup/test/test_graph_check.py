#!/usr/bin/env python3
"""replay.launch refuses to start beside a live rig (issue 15, part 3).

skater_bringup.graph_check's rule on hand-made system states, then the replay_guard script and
replay.launch itself against a master of their own (rosmaster on a free port, no nodes: the
"live" nodes and publishers are registered with the master directly, so nothing else runs).
"""

import os
import socket
import subprocess
import tempfile
import time
import unittest

import rosgraph

from skater_bringup.graph_check import clashes, graph_nodes

REPLAY_NODES = ["/rosbag_play", "/robot_state_publisher", "/desired/robot_state_publisher", "/view_helpers"]
TOPICS = ["/joint_states", "/clock"]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Rule(unittest.TestCase):
    IDLE = [[["/rosout_agg", ["/rosout"]]], [["/rosout", ["/rosout"]]], [["/rosout/get_loggers", ["/rosout"]]]]

    def test_idle_master_has_no_clash(self):
        self.assertEqual(graph_nodes(self.IDLE), ["/rosout"])
        self.assertEqual(clashes(self.IDLE, REPLAY_NODES, TOPICS, ["/skater_driver"]), [])
        self.assertEqual(clashes([], REPLAY_NODES, TOPICS, ["/skater_driver"]), [])

    def test_live_rig_named(self):
        live = [
            [
                ["/joint_states", ["/skater_driver"]],
                ["/clock", ["/skater_driver"]],
                ["/tf", ["/robot_state_publisher"]],
            ],
            [["/joint_states", ["/robot_state_publisher", "/planner"]]],
            [["/skater_driver/advance", ["/skater_driver"]]],
        ]
        out = clashes(live, REPLAY_NODES, TOPICS, ["/skater_driver"])
        self.assertEqual(len(out), 4, out)
        self.assertIn("node /skater_driver is running (a live rig)", out)
        self.assertTrue(any(line.startswith("node /robot_state_publisher is running") for line in out), out)
        self.assertTrue(any(line.startswith("topic /joint_states is published by /skater_driver") for line in out), out)
        self.assertTrue(any(line.startswith("topic /clock is published by /skater_driver") for line in out), out)

    def test_a_node_known_only_by_its_service_counts(self):
        state = [[], [], [["/view_helpers/get_loggers", ["/view_helpers"]]]]
        self.assertEqual(len(clashes(state, REPLAY_NODES, TOPICS, [])), 1)

    def test_a_subscriber_of_the_topics_is_no_clash(self):
        state = [[], [["/joint_states", ["/some_listener"]]], []]
        self.assertEqual(clashes(state, REPLAY_NODES, TOPICS, ["/skater_driver"]), [])


class AgainstAMaster(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.port = free_port()
        cls.uri = f"http://127.0.0.1:{cls.port}"
        cls.home = tempfile.mkdtemp(prefix="skater_guard_")
        cls.env = dict(os.environ, ROS_MASTER_URI=cls.uri, ROS_HOME=cls.home, PATH="/usr/bin:" + os.environ["PATH"])
        cls.master = subprocess.Popen(
            ["rosmaster", "--core", "-p", str(cls.port)],
            env=cls.env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        m = rosgraph.Master("/test_graph_check", master_uri=cls.uri)
        for _ in range(300):
            try:
                m.getSystemState()
                break
            except OSError:
                time.sleep(0.1)
        else:
            raise AssertionError(f"rosmaster on {cls.uri} did not answer")

    @classmethod
    def tearDownClass(cls):
        cls.master.terminate()
        cls.master.wait(timeout=30)

    def guard(self, *args):
        return subprocess.run(
            ["rosrun", "skater_bringup", "replay_guard", *args],
            env=self.env,
            capture_output=True,
            text=True,
            timeout=60,
        )

    def register_driver(self):
        """A fake live driver: /skater_driver publishing /joint_states (registered, not running)."""
        m = rosgraph.Master("/skater_driver", master_uri=self.uri)
        m.registerPublisher("/joint_states", "sensor_msgs/JointState", "http://127.0.0.1:9/")
        return m

    def test_1_idle_then_live(self):
        r = self.guard("--nodes", *REPLAY_NODES)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("no live rig", r.stdout)
        m = self.register_driver()
        try:
            r = self.guard("--nodes", *REPLAY_NODES)
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            self.assertIn("node /skater_driver is running", r.stderr)
            self.assertIn("topic /joint_states is published by /skater_driver", r.stderr)
            self.assertIn("Stop the live graph first", r.stderr)
            # replay.launch stops at the guard: exit non-zero with the guard's message, no node started
            before = sorted(graph_nodes(m.getSystemState()))
            lr = subprocess.run(
                ["roslaunch", "skater_bringup", "replay.launch", "bag:=/nonexistent/experiment.bag", "rviz:=false"],
                env=self.env,
                capture_output=True,
                text=True,
                timeout=120,
            )
            self.assertNotEqual(lr.returncode, 0, lr.stdout)
            self.assertIn("refusing to replay beside a live graph", lr.stderr + lr.stdout)
            self.assertIn("node /skater_driver is running", lr.stderr + lr.stdout)
            self.assertEqual(sorted(graph_nodes(m.getSystemState())), before, "replay.launch started nodes")
        finally:
            m.unregisterPublisher("/joint_states", "http://127.0.0.1:9/")
        self.assertEqual(self.guard("--nodes", *REPLAY_NODES).returncode, 0)

    def test_2_no_master_is_nothing_live(self):
        env = dict(self.env, ROS_MASTER_URI=f"http://127.0.0.1:{free_port()}")
        r = subprocess.run(
            ["rosrun", "skater_bringup", "replay_guard"], env=env, capture_output=True, text=True, timeout=60
        )
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("no master", r.stdout)

    def test_3_bad_arguments_exit_2(self):
        r = self.guard("--nodes", "rosbag_play")
        self.assertEqual(r.returncode, 2)
        self.assertIn("'rosbag_play' is not a global name", r.stderr)
        r = self.guard("--timeout", "0")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--timeout 0.0 must be > 0 s", r.stderr)


if __name__ == "__main__":
    unittest.main()
