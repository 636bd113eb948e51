#!/usr/bin/env python3
"""The README's by-hand path, run as written (issue 15, part 3).

Takes the fenced block between `<!-- by-hand:begin` and `<!-- by-hand:end -->` of the workspace's
README.md, checks that it still has the shape this test knows (one command per line, in this
order: SHAPE; a changed block fails here rather than being run half-understood), puts free ports
and a temporary directory in place of 11311, 20110, 20111 and /tmp/exp, and feeds the lines one by
one to a single bash (`eval`, so `&`, `jobs`, `wait` and `export` behave as in a user's
terminal), with its own ROS_HOME, from the workspace root. Then it checks:
- every foreground command's exit status: the experiment's 0 = every step converged (also read
  back from summary.yaml), the bag complete (the experiment's own check, exit 3 otherwise, and
  skater_bringup.analysis.load: nothing missing, every summary script matched to its run by
  script_id), plot_experiment 0 with its four PNGs and its loop table;
- the live graph loaded the shipped configs: every driver.yaml / planner.yaml key the launch
  files do not override has the file's value on the master; the view helpers and the ghost's
  robot_state_publisher run; live_view keeps running;
- the README's replay line refuses to start beside that live graph (non-zero, naming
  /skater_driver) and leaves it intact (the same nodes, one /joint_states publisher);
- the stop line (`kill $(jobs -p); wait`) leaves no process of the run behind;
- then the same replay line starts: on its own master, /rosbag_play the one publisher of /clock
  and /joint_states, robot_state_publisher (and the ghost's) and view_helpers up, /tf flowing;
  it is stopped with SIGINT (Ctrl-C) once that holds.
Every process the shell started is found through /proc (children, grandchildren: roslaunch puts
its nodes in sessions of their own) and killed at the end if still alive, whatever failed.
"""

import os
import re
import select
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospkg
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # graph_tools beside this file
from graph_tools import Master, free_tcp_port, free_udp_ports

WS = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
# another README (a changed copy) to show that the test fails on a broken block
README = os.environ.get("SKATER_BY_HAND_README", os.path.join(WS, "README.md"))
BEGIN, END = "<!-- by-hand:begin", "<!-- by-hand:end -->"

# (role, how the line starts, runs in the background): the block's shape, in order
SHAPE = [
    ("setup", "source devel/setup.bash", False),
    ("master_uri", "export ROS_MASTER_URI=http://localhost:11311", False),
    ("roscore", "roscore -p 11311", True),
    ("sim_time", "until rosparam set use_sim_time true", False),
    ("sim", "roslaunch skater_sim sim.launch ", True),
    ("driver", "roslaunch skater_driver driver.launch ", True),
    ("planner", "roslaunch skater_planner planner.launch ", True),
    ("view", "roslaunch skater_bringup view.launch", True),
    ("live_view", "rosrun skater_bringup live_view", True),
    ("experiment", "rosrun skater_bringup experiment ", False),
    ("plot", "rosrun skater_bringup plot_experiment ", False),
    ("stop", "kill $(jobs -p)", False),
    ("replay", "roslaunch skater_bringup replay.launch ", False),
]
# hang guards, not thresholds: a command that has not finished by then is reported as hung;
# together within the TIMEOUT tests/CMakeLists.txt registers (900 s)
TIMEOUT = {"experiment": 480.0, "plot": 120.0, "stop": 90.0, "replay": 120.0}
PLOTS = ("fig4_4_joints.png", "fig4_5_psi3.png", "tracking_error.png", "shape_path.png")
# launch-file overrides of the shipped configs (driver.launch, planner.launch with the block's args)
DRIVER_SET = {
    "bus",
    "clock",
    "calibration_file",
    "joint_states_rate",
    "controller_state_rate",
    "publish_clock",
    "lockstep_timeout",
    "lockstep_gated",
}
PLANNER_SET = {"max_velocity", "max_acceleration", "friction_source", "wait_for_execution", "model"}


def by_hand_block(text):
    """The README's by-hand lines, [(role, line, background)], or AssertionError naming the change."""
    if text.count(BEGIN) != 1 or text.count(END) != 1:
        raise AssertionError(f"README.md: want one '{BEGIN}' and one '{END}' marker")
    body = text[text.index(BEGIN) : text.index(END)]
    m = re.search(r"```sh\n(.*?)```", body, re.S)
    if not m:
        raise AssertionError("README.md: no ```sh fenced block between the by-hand markers")
    lines = [ln.rstrip() for ln in m.group(1).splitlines() if ln.strip()]
    if len(lines) != len(SHAPE):
        raise AssertionError(
            f"README.md by-hand block: {len(lines)} lines, this test knows {len(SHAPE)}: " + "; ".join(lines)
        )
    out = []
    for (role, start, bg), line in zip(SHAPE, lines):
        if not line.startswith(start):
            raise AssertionError(f"README.md by-hand block: the {role} line is '{line}', want it to start '{start}'")
        if line.endswith("&") != bg:
            raise AssertionError(
                f"README.md by-hand block: the {role} line '{line}' should "
                + ("end in '&' (a node that keeps running)" if bg else "not end in '&'")
            )
        if "#" in line:
            raise AssertionError(f"README.md by-hand block: no comments in the lines ('{line}'): they are run as is")
        out.append((role, line, bg))
    return out


def proc_start(pid):
    """(pid, start time in ticks) identifies a process across PID reuse; None if it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return int(f.read().rsplit(")", 1)[1].split()[19])
    except (OSError, IndexError, ValueError):
        return None


def descendants(root):
    """{(pid, start)} of every live process under root (by parent pid, recursively)."""
    children = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(d))
    out, todo = set(), [root]
    while todo:
        for c in children.get(todo.pop(), []):
            st = proc_start(c)
            if st is not None:
                out.add((c, st))
                todo.append(c)
    return out


def alive(procs):
    return {(p, s) for p, s in procs if proc_start(p) == s}


def cmdline(pid):
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return ""


class Shell:
    """One bash that runs lines as a user's terminal would; fd `sent` reports each line's status."""

    LOOP = 'exec 4<&0 </dev/null; while IFS= read -r -u 4 __line; do eval "$__line"; echo "__rc $?" >&{fd}; done'

    def __init__(self, env, log):
        self.r, w = os.pipe()
        self.proc = subprocess.Popen(
            ["bash", "-c", self.LOOP.format(fd=w)],
            stdin=subprocess.PIPE,
            stdout=log,
            stderr=subprocess.STDOUT,
            cwd=WS,
            env=env,
            pass_fds=(w,),
            start_new_session=True,
        )
        os.close(w)
        self.buf = b""
        self.seen = set()  # every process seen under the shell

    def snapshot(self):
        self.seen |= descendants(self.proc.pid)

    def run(self, line, timeout, poll=None):
        """Sends the line; returns its exit status, or raises AssertionError after timeout s of wall time.
        poll(): called about once a second while the line runs."""
        self.proc.stdin.write((line + "\n").encode())
        self.proc.stdin.flush()
        t_end = time.monotonic() + timeout
        while True:
            self.snapshot()
            m = re.search(rb"__rc (\d+)\n", self.buf)
            if m:
                self.buf = self.buf[m.end() :]
                return int(m.group(1))
            left = t_end - time.monotonic()
            if left <= 0 or self.proc.poll() is not None:
                raise AssertionError(
                    f"'{line}' did not finish within {timeout:.0f} s (shell alive: {self.proc.poll() is None})"
                )
            ready, _, _ = select.select([self.r], [], [], min(1.0, left))
            if ready:
                self.buf += os.read(self.r, 4096)
            if poll is not None:
                poll()

    def children_running(self, needle):
        """pids of the processes under the shell whose command line contains needle."""
        return [p for p, _ in descendants(self.proc.pid) if needle in cmdline(p)]

    def close(self):
        """Stops everything the shell started: its jobs as the README does, then any survivor."""
        self.snapshot()
        if self.proc.poll() is None:
            for p in self.children_running("roslaunch"):
                try:
                    os.kill(p, signal.SIGINT)
                except ProcessLookupError:
                    pass
            try:
                self.proc.stdin.write(b"kill $(jobs -p) 2>/dev/null; wait; exit\n")
                self.proc.stdin.flush()
                self.proc.wait(timeout=90)
            except (BrokenPipeError, subprocess.TimeoutExpired):
                pass
        for sig, grace in ((signal.SIGTERM, 10.0), (signal.SIGKILL, 5.0)):
            left = alive(self.seen | {(self.proc.pid, proc_start(self.proc.pid))})
            for p, _ in left:
                try:
                    os.kill(p, sig)
                except ProcessLookupError:
                    pass
            t_end = time.monotonic() + grace
            while alive(left) and time.monotonic() < t_end:
                time.sleep(0.2)
        if self.proc.poll() is None:
            self.proc.wait(timeout=10)
        os.close(self.r)


class ReadmeByHand(unittest.TestCase):
    def test_block_shape_is_checked(self):
        # the parser itself: a block of another shape is refused, naming the line
        good = open(README).read()
        by_hand_block(good)
        with self.assertRaisesRegex(AssertionError, "the driver line"):
            by_hand_block(good.replace("roslaunch skater_driver driver.launch", "rosrun skater_driver driver", 1))
        with self.assertRaisesRegex(AssertionError, "should end in '&'"):
            by_hand_block(
                good.replace("roslaunch skater_bringup view.launch &", "roslaunch skater_bringup view.launch", 1)
            )

    def test_by_hand_path(self):
        text = open(README).read()
        block = by_hand_block(text)
        base = tempfile.mkdtemp(prefix="skater_by_hand_")
        outdir = os.path.join(base, "exp")
        port = free_tcp_port()
        sim_port, drv_port = free_udp_ports(2)
        subst = {"11311": str(port), "20110": str(sim_port), "20111": str(drv_port), "/tmp/exp": outdir}
        for token in subst:
            self.assertIn(token, "\n".join(line for _, line, _ in block), f"the block no longer uses {token}")
        lines = []
        for role, line, bg in block:
            for k, v in subst.items():
                line = line.replace(k, v)
            lines.append((role, line, bg))
        env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_") and k != "DISPLAY"}
        env.update(ROS_HOME=os.path.join(base, "ros_home"), PATH="/usr/bin:" + os.environ.get("PATH", ""))
        master = Master(f"http://127.0.0.1:{port}")
        log_path = os.path.join(base, "shell.log")
        print(f"by-hand: shell output in {log_path}")
        with open(log_path, "wb") as log:
            sh = Shell(env, log)
            try:
                self.run_block(sh, lines, master, outdir, log_path)
            except BaseException:
                sh.close()
                print(open(log_path, errors="replace").read()[-6000:])
                raise
            sh.close()

    def run_block(self, sh, lines, master, outdir, log_path):
        role_line = {role: line for role, line, _ in lines}
        t0 = time.monotonic()
        for role, line, bg in lines:
            if role == "stop":
                self.check_live_graph(sh, master, role_line["replay"], log_path)
                sh.snapshot()
                before = set(sh.seen)
            rc = sh.run(
                line, TIMEOUT.get(role, 120.0), poll=(self.replay_poll(sh, master) if role == "replay" else None)
            )
            print(f"by-hand: [{time.monotonic() - t0:7.1f} s] rc {rc}: {line}")
            if role == "replay":
                self.assertTrue(self.replay_ok, "the replay ended before it was seen running")
                self.assertIn(rc, (0, 130), "replay.launch after SIGINT")
                continue
            self.assertEqual(rc, 0, f"'{line}' exited {rc}")
            if role == "experiment":
                self.check_experiment(outdir)
            elif role == "plot":
                self.check_plots(outdir, open(log_path, errors="replace").read())
            elif role == "stop":
                left = alive(before) - {(sh.proc.pid, proc_start(sh.proc.pid))}
                self.assertFalse(
                    left, "left running after the stop line: " + "; ".join(f"{p} {cmdline(p)}" for p, _ in left)
                )
                self.assertFalse(master.up(), "the master still answers after the stop line")

    def check_experiment(self, outdir):
        with open(os.path.join(outdir, "summary.yaml")) as f:
            s = yaml.safe_load(f)
        self.assertEqual(s["clock"], "gated lockstep")
        self.assertEqual(s.get("record_missing", []), [], "the experiment found its bag incomplete")
        self.assertEqual(len(s["steps"]), 2, "the default steps: +pi/2, -pi/4")
        for st in s["steps"]:
            self.assertTrue(st["converged"], f"step {st['delta']:+.4f} rad did not converge: {st}")
            self.assertLessEqual(abs(st["final_error"]), st["tolerance"])
        from skater_bringup import analysis

        ex = analysis.load(s["bag"], os.path.join(outdir, "summary.yaml"))
        self.assertEqual(ex.missing, [], "the bag lacks part of what the summary lists")
        ids = [sc["script_id"] for st in s["steps"] for sc in st["scripts"]]
        self.assertEqual([r.script_id for r in ex.runs], ids, "every summary script matched to its run by script_id")
        for r in ex.runs:
            self.assertEqual(r.script.stamp, int(r.entry["script_stamp"]))
        print(
            f"by-hand: converged, {len(ids)} scripts, final errors "
            + ", ".join(f"{1e3 * st['final_error']:+.2f} mrad" for st in s["steps"])
        )

    def check_plots(self, outdir, log):
        for name in PLOTS:
            p = os.path.join(outdir, name)
            self.assertTrue(os.path.isfile(p), f"plot_experiment did not write {p}")
            with open(p, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", f"{p} is not a PNG")
            self.assertIn(f"wrote {p}", log)
        self.assertIn("loop-by-loop phase", log)

    def check_live_graph(self, sh, master, replay_line, log_path):
        nodes, pubs = master.state()
        for n in (
            "/sim",
            "/skater_driver",
            "/planner",
            "/robot_state_publisher",
            "/desired/robot_state_publisher",
            "/view_helpers",
        ):
            self.assertIn(n, nodes, f"{n} is not running in the by-hand graph")
        self.assertEqual(pubs.get("/joint_states"), ["/skater_driver"])
        self.assertTrue(master.param("/use_sim_time"))
        rp = rospkg.RosPack()
        for pkg, ns, overridden in (
            ("skater_driver", "/skater_driver", DRIVER_SET),
            ("skater_planner", "/planner", PLANNER_SET),
        ):
            cfg_file = os.path.join(rp.get_path(pkg), "config", ns.strip("/").replace("skater_", "") + ".yaml")
            with open(cfg_file) as f:
                cfg = yaml.safe_load(f)
            for key, value in cfg.items():
                if key not in overridden:
                    self.assertEqual(master.param(f"{ns}/{key}"), value, f"{ns}/{key}: not {cfg_file}'s value")
        self.assertEqual(master.param("/planner/max_velocity"), 5.0)
        self.assertEqual(master.param("/planner/friction_source"), "/sim/effective_physics")
        self.assertIs(master.param("/skater_driver/lockstep_gated"), True)
        self.assertTrue(sh.children_running("live_view"), "live_view is not running")
        # the README's replay line beside the live graph: refused, the graph intact
        size = os.path.getsize(log_path)
        rc = sh.run(replay_line, TIMEOUT["replay"])
        with open(log_path, errors="replace") as f:
            f.seek(size)
            said = f.read()
        self.assertNotEqual(rc, 0, "replay.launch started beside the live graph")
        self.assertIn("refusing to replay beside a live graph", said)
        self.assertIn("node /skater_driver is running", said)
        nodes2, pubs2 = master.state()
        self.assertEqual(nodes2, nodes, "the refused replay changed the live graph")
        self.assertEqual(pubs2.get("/joint_states"), ["/skater_driver"])
        print("by-hand: replay refused beside the live graph, graph intact")

    def replay_poll(self, sh, master):
        self.replay_ok = False
        state = {"t": None}

        def poll():
            if self.replay_ok or not master.up():
                return
            try:
                nodes, pubs = master.state()
            except (OSError, AssertionError):
                return
            want = {"/rosbag_play", "/robot_state_publisher", "/desired/robot_state_publisher", "/view_helpers"}
            if (
                not want <= nodes
                or pubs.get("/clock") != ["/rosbag_play"]
                or pubs.get("/joint_states") != ["/rosbag_play"]
            ):
                return
            if state["t"] is None:  # /tf from robot_state_publisher on the replayed joint states
                env = dict(os.environ, ROS_MASTER_URI=master.uri, PATH="/usr/bin:" + os.environ.get("PATH", ""))
                r = subprocess.run(
                    ["rostopic", "echo", "-n", "1", "/tf"], env=env, capture_output=True, text=True, timeout=120
                )
                if r.returncode != 0 or "middle_body" not in r.stdout:
                    return
                self.assertNotIn("/skater_driver", master.state()[0])
                self.replay_ok = True
                print(
                    "by-hand: replay running on its own master: /rosbag_play the one publisher of /clock and "
                    "/joint_states, robot_state_publisher, the ghost and view_helpers up, /tf flowing"
                )
                for p in sh.children_running("replay.launch"):
                    os.kill(p, signal.SIGINT)  # Ctrl-C

        return poll


if __name__ == "__main__":
    unittest.main()
