#!/usr/bin/env python3
"""Writes a synthetic experiment bag (/joint_states of the rig) for the replay tests.

usage: make_replay_bag.py OUT.bag [DURATION_S]
Every joint moves at constant velocity (inside the arm limits for the whole bag), so tf's
interpolation between any two recorded states is exact: a state that robot_state_publisher drops
on a loaded machine cannot change the transforms the test expects. The closed-form trajectory is
importable as `trajectory(t)` so tests can compare tf against it.
"""

import sys

T0 = 1000.0  # bag start time [s] (sim time; keeps t > 0 well away from zero stamps)
RATE = 100.0  # [Hz]


def trajectory(t: float):
    """(psi3, psi1, psi2) at bag-relative time t [s]."""
    return (0.2 * t - 1.0, 1.0 + 0.06 * t, 5.0 - 0.06 * t)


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
