"""What the system tests that start their own ROS graph share: free ports, stopping a process
group, and the master's XML-RPC API (ROS Master API: getSystemState, getParam, ...)."""

import os
import signal
import socket
import subprocess
import xmlrpc.client


def free_tcp_port(host="127.0.0.1"):
    """A TCP port nothing listens on at `host` now (a master's -p)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def free_udp_ports(n, host="127.0.0.1"):
    """n distinct free UDP ports at `host`, sorted (the simulator's and the driver's ends)."""
    ports = set()
    while len(ports) < n:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.bind((host, 0))
            ports.add(s.getsockname()[1])
    return sorted(ports)


def kill_group(proc, sig=signal.SIGINT, wait=30.0):
    """Stop the process group of `proc` (started with start_new_session=True): `sig`, then
    SIGKILL after `wait` seconds. Leaves no process behind."""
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


class Master:
    """The ROS master at `uri`, asked as `caller`."""

    def __init__(self, uri, caller="/skater_tests"):
        self.uri, self.caller = uri, caller

    def call(self, name, *args):
        """The answer's value; None when no master answers (yet) or it returns an error code."""
        try:
            code, _, val = getattr(xmlrpc.client.ServerProxy(self.uri), name)(self.caller, *args)
        except OSError:
            return None
        return val if code == 1 else None

    def checked(self, name, *args):
        """The answer's value. @throw AssertionError naming the call on an error code or no answer."""
        try:
            code, msg, val = getattr(xmlrpc.client.ServerProxy(self.uri), name)(self.caller, *args)
        except OSError as e:
            raise AssertionError(f"master {self.uri} {name}{args}: {e}") from None
        if code != 1:
            raise AssertionError(f"master {name}{args}: {msg}")
        return val

    def up(self):
        return self.call("getPid") is not None

    def nodes(self):
        state = self.call("getSystemState") or [[], [], []]
        return {n for section in state for _, ns in section for n in ns}

    def state(self):
        """(nodes, {topic: sorted publisher nodes}). @throw AssertionError when the master does not answer"""
        pubs, subs, srvs = self.checked("getSystemState")
        nodes = {n for section in (pubs, subs, srvs) for _, ns in section for n in ns}
        return nodes, {t: sorted(ns) for t, ns in pubs}

    def param(self, name):
        return self.checked("getParam", name)
