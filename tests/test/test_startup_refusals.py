#!/usr/bin/env python3
"""The nodes' documented start-up refusals, each provoked on a master of its own (free port):

- the simulator refuses the in-process bus (loopback://) in real time (it has no clock there);
- the driver in its own process refuses loopback:// at once (no box can be beside it);
- the driver nodelet refuses loopback:// outside lockstep;
- the driver nodelet on loopback:// with no simulator in its manager gives up after its 60 s
  wait for the box, saying what to load, and shuts the manager down.
Each names the parameter and the value. Nothing is left running.
"""

import os
import subprocess
import sys
import tempfile
import time
import unittest

import rospkg

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # graph_tools beside this file
from graph_tools import free_tcp_port, kill_group

URDF = os.path.join(rospkg.RosPack().get_path("skater_description"), "urdf", "skater.urdf")


class StartupRefusals(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.port = free_tcp_port()
        cls.home = tempfile.mkdtemp(prefix="skater_startup_")
        cls.env = dict(
            os.environ,
            PATH="/usr/bin:" + os.environ.get("PATH", ""),
            ROS_MASTER_URI=f"http://127.0.0.1:{cls.port}",
            ROS_HOME=cls.home,
            ROS_IP="127.0.0.1",
        )
        cls.master = subprocess.Popen(
            ["rosmaster", "--core", "-p", str(cls.port)],
            env=cls.env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        deadline = time.time() + 30
        while time.time() < deadline:
            if subprocess.run(["rosparam", "list"], env=cls.env, capture_output=True).returncode == 0:
                break
            time.sleep(0.2)

    @classmethod
    def tearDownClass(cls):
        kill_group(cls.master)

    def run_node(self, args, timeout=60):
        """(exit code, output) of a node that must exit on its own."""
        p = subprocess.Popen(
            args, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True
        )
        try:
            out, _ = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            kill_group(p)
            self.fail(f"{' '.join(args)} did not exit within {timeout} s")
        return p.returncode, out

    def test_sim_refuses_loopback_in_real_time(self):
        rc, out = self.run_node(
            ["rosrun", "skater_sim", "sim", "_transport:=loopback://x", "_clock:=realtime", f"_urdf:={URDF}"]
        )
        self.assertNotEqual(rc, 0, out)
        self.assertIn("'~transport' = 'loopback://x'", out)
        self.assertIn("needs '~clock' = lockstep", out)

    def test_standalone_driver_refuses_loopback(self):
        rc, out = self.run_node(
            ["rosrun", "skater_driver", "driver", "_bus:=loopback://x", "_clock:=lockstep", f"_urdf_file:={URDF}"]
        )
        self.assertNotEqual(rc, 0, out)
        self.assertIn("'/skater_driver/bus' = 'loopback://x' is the in-process bus of a nodelet manager", out)
        self.assertNotIn("waiting for the box", out, "refused at once, not after a wait")

    def nodelet(self, name, *params, timeout=120):
        """Starts a manager, loads the driver nodelet with `params`; (manager output, loader rc)."""
        mgr = f"/mgr_{name}"
        manager = subprocess.Popen(
            ["rosrun", "nodelet", "nodelet", "manager", f"__name:={mgr[1:]}"],
            env=self.env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            start_new_session=True,
        )
        try:
            for p in params:
                key, _, value = p.partition(":=")
                subprocess.run(["rosparam", "set", f"/{name}/{key}", value], env=self.env, check=True)
            rc, _ = self.run_node(
                ["rosrun", "nodelet", "nodelet", "load", "skater_driver/Driver", mgr, f"__name:={name}"],
                timeout=timeout,
            )
            try:
                out, _ = manager.communicate(timeout=15)  # the manager exits (requestShutdown) or is stopped
            except subprocess.TimeoutExpired:
                kill_group(manager)
                out = manager.stdout.read() if manager.stdout else ""
            return out, rc
        finally:
            kill_group(manager)

    def test_driver_nodelet_refuses_loopback_in_real_time(self):
        out, rc = self.nodelet("drv_rt", "bus:=loopback://y", "clock:=realtime", f"urdf_file:={URDF}")
        self.assertIn("'/drv_rt/bus' = 'loopback://y' needs '/drv_rt/clock' = lockstep", out)
        self.assertNotEqual(rc, 0, "the loader reports the failed load")

    def test_driver_nodelet_gives_up_waiting_for_the_box(self):
        t0 = time.monotonic()
        out, _ = self.nodelet("drv_wait", "bus:=loopback://z", "clock:=lockstep", f"urdf_file:={URDF}", timeout=180)
        self.assertIn("waiting for the box on loopback://z", out)
        self.assertIn("no box on 'loopback://z' after 60 s: load skater_sim/Sim with ~transport loopback://z", out)
        self.assertGreaterEqual(time.monotonic() - t0, 60.0, "it waited its 60 s first")


if __name__ == "__main__":
    import rosunit

    rosunit.unitrun("skater_tests", "startup_refusals", StartupRefusals)
