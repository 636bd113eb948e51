#!/usr/bin/env python3
"""Test helper: a fake rig for the planner's rostest.  Publishes /joint_states (arm1_joint,
arm2_joint, free_joint) at 100 Hz from ~start; when a skater_msgs/JointScript arrives on
planner/script it plays it back in real time (arms from the knots, free joint from the
script's predicted psi3), as an ideal driver + plant would."""

import threading

import numpy as np
import rospy
from sensor_msgs.msg import JointState
from skater_msgs.msg import JointScript


def main():
    rospy.init_node("fake_rig")
    state = list(rospy.get_param("~start", [3.0, 3.0, 0.0]))
    lock = threading.Lock()
    play = {}

    def on_script(msg):
        with lock:
            play["t0"] = rospy.Time.now()
            play["t"] = np.array([p.time_from_start.to_sec() for p in msg.trajectory.points])
            play["q"] = np.array([p.positions for p in msg.trajectory.points])
            play["psi3"] = np.array(msg.predicted_psi3)

    rospy.Subscriber("planner/script", JointScript, on_script)
    pub = rospy.Publisher("joint_states", JointState, queue_size=10)
    rate = rospy.Rate(100)
    while not rospy.is_shutdown():
        with lock:
            if play:
                el = (rospy.Time.now() - play["t0"]).to_sec()
                state = [
                    float(np.interp(el, play["t"], play["q"][:, 0])),
                    float(np.interp(el, play["t"], play["q"][:, 1])),
                    float(np.interp(el, play["t"], play["psi3"])),
                ]
        pub.publish(JointState(name=["arm1_joint", "arm2_joint", "free_joint"], position=state))
        rate.sleep()


if __name__ == "__main__":
    main()
