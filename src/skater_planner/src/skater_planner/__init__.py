"""skater_planner: geometric-phase steering of the planar skater (Walsh & Sastry 1991, ch. 3).

ROS-free library: ``systems`` (Prop. 2 kinematics, xi of eq. 3.2), ``reconstruction`` (eq. 3.3),
``loops`` (loop shapes, max-phase search, Prop. 4 minimum-effort loops), ``script`` (smooth
timed joint scripts), ``planner`` (the memo's 4-step steering, sec. 3.3), ``verify`` (independent
adaptive integration of Prop. 2 along scripts), ``unicycle`` (sec. 2.4/3.4), ``figures``.
"""
