#!/usr/bin/env python3
"""Writes a synthetic experiment bag (/joint_states of the rig) for the replay tests.

usage: make_replay_bag.py OUT.bag [DURATION_S]
The arms run a loop around (2.0, 4.2) rad and the free joint turns slowly; the same closed-form
trajectory is importable as `trajectory(t)` so tests can compare tf against it.
"""
import math
import sys

T0 = 1000.0  # bag start time [s] (sim time; keeps t > 0 well away from zero stamps)
RATE = 100.0  # [Hz]


def trajectory(t: float):
    """(psi3, psi1, psi2) at bag-relative time t [s]."""
    w = 2 * math.pi / 4.0
    return (0.3 * math.sin(0.5 * t) + 0.05 * t, 2.0 + 0.5 * math.sin(w * t), 4.2 + 0.5 * math.cos(w * t))


def main(argv):
    import rosbag
    import rospy
    from sensor_msgs.msg import JointState

    out = argv[1]
    duration = float(argv[2]) if len(argv) > 2 else 60.0
    with rosbag.Bag(out, "w") as bag:
        n = int(duration * RATE)
        for i in range(n + 1):
            t = i / RATE
            stamp = rospy.Time.from_sec(T0 + t)
            p3, p1, p2 = trajectory(t)
            js = JointState(name=["free_joint", "arm1_joint", "arm2_joint"], position=[p3, p1, p2])
            js.header.stamp = stamp
            bag.write("/joint_states", js, stamp)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
