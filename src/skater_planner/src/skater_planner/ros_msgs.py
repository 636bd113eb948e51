"""Plan -> skater_msgs/JointScript (trajectory_msgs/JointTrajectory + metadata), and plain
dict/YAML/bag output.  Uses only the generated message classes: no master, no rospy node."""

from __future__ import annotations

import math
from typing import Dict

import numpy as np

from .planner import Plan
from .systems import System

ARM_JOINTS = ("arm1_joint", "arm2_joint")


def plan_to_msg(plan: Plan, system: System, frame_id: str = "", stamp=None):
    """skater_msgs/JointScript of the plan (knots every <= plan.knot_spacing s)."""
    import genpy
    from skater_msgs.msg import InertiaCoefficients, JointScript
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    k = plan.knots(system)
    traj = JointTrajectory()
    traj.joint_names = list(ARM_JOINTS)
    traj.header.frame_id = frame_id
    # time_from_start as genpy.Duration.from_sec computes it (secs = int(t), nsecs = int((t - secs)
    # 1e9)), for all knots at once, and the points' fields positionally (positions, velocities,
    # accelerations, effort, time_from_start): the same message in about half the time
    t = np.asarray(k["t"], dtype=float)
    secs = t.astype(np.int64)
    nsecs = ((t - secs) * 1000000000).astype(np.int64)
    Point, Duration = JointTrajectoryPoint, genpy.Duration
    traj.points = [
        Point(p, v, a, [], Duration(s, n))
        for p, v, a, s, n in zip(k["pos"].tolist(), k["vel"].tolist(), k["acc"].tolist(), secs.tolist(), nsecs.tolist())
    ]
    msg = JointScript()
    if stamp is not None:
        msg.header.stamp = stamp
        traj.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.trajectory = traj
    msg.predicted_psi3 = np.asarray(k["psi3"], dtype=float).tolist()
    msg.start_psi3 = float(plan.script.start_psi3)
    msg.target_psi3 = float(plan.target_psi3)
    msg.predicted_final_psi3 = float(plan.predicted_final_psi3)
    msg.method = plan.method
    msg.loop_count = int(plan.loop_count)
    msg.loop_amplitude = float(plan.loop_amplitude)
    msg.phase_per_loop = float(plan.phase_per_loop)
    msg.effort = float(plan.effort)
    msg.duration = float(plan.script.duration)
    msg.model = plan.model
    kc = getattr(system, "k", None)
    if kc is not None:
        msg.k = InertiaCoefficients(mode=plan.model, **{n: float(v) for n, v in kc.as_dict().items()})
    return msg


def plan_to_dict(plan: Plan, system: System) -> Dict[str, object]:
    """The same content as plain Python types (for YAML)."""
    k = plan.knots(system)
    kc = getattr(system, "k", None)
    return {
        "method": plan.method,
        "model": plan.model,
        "k": {n: float(v) for n, v in kc.as_dict().items()} if kc is not None else {},
        "start_psi3": float(plan.script.start_psi3),
        "target_psi3": None if math.isnan(plan.target_psi3) else float(plan.target_psi3),
        "predicted_final_psi3": float(plan.predicted_final_psi3),
        "loop_count": int(plan.loop_count),
        "loop_amplitude": float(plan.loop_amplitude),
        "phase_per_loop": float(plan.phase_per_loop),
        "effort": float(plan.effort),
        "duration": float(plan.script.duration),
        "trajectory": {
            "joint_names": list(ARM_JOINTS),
            "points": [
                {
                    "time_from_start": float(k["t"][i]),
                    "positions": [float(x) for x in k["pos"][i]],
                    "velocities": [float(x) for x in k["vel"][i]],
                    "accelerations": [float(x) for x in k["acc"][i]],
                }
                for i in range(len(k["t"]))
            ],
        },
        "predicted_psi3": [float(x) for x in k["psi3"]],
    }


def write_script(plan: Plan, system: System, path: str, topic: str = "/planner/script") -> None:
    """Write the plan as YAML (.yaml/.yml) or as a one-message rosbag (.bag)."""
    if path.endswith(".bag"):
        import rosbag

        with rosbag.Bag(path, "w") as bag:
            bag.write(topic, plan_to_msg(plan, system))
        return
    if not (path.endswith(".yaml") or path.endswith(".yml")):
        raise ValueError(f"script file '{path}': use a .yaml, .yml or .bag name")
    import yaml

    with open(path, "w", encoding="utf-8") as f:
        yaml.dump(
            plan_to_dict(plan, system),
            f,
            Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper),
            default_flow_style=None,
            sort_keys=False,
            width=120,
        )  # libyaml: ~4x faster on long scripts


def plot_plan(plan: Plan, system: System, box, path: str) -> None:
    """PNG: the planned shape path inside the limits, and the predicted psi3(t)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    k = plan.knots(system)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    g = np.linspace(min(box.lower) - 0.1, max(box.upper) + 0.1, 120)
    X = system.xi(*np.meshgrid(g, g, indexing="ij"))
    a.contourf(g, g, X.T, 30, cmap="RdBu_r", alpha=0.6)
    a.contour(g, g, X.T, levels=[0.0], colors="k", linewidths=0.8)
    lo, hi = box.lower, box.upper
    a.plot([lo[0], hi[0], hi[0], lo[0], lo[0]], [lo[1], lo[1], hi[1], hi[1], lo[1]], "g-", label="limits - margin")
    a.plot(k["pos"][:, 0], k["pos"][:, 1], "b-", lw=1.0, label="shape path")
    a.plot(*k["pos"][0], "go", label="start")
    a.plot(*k["pos"][-1], "r*", ms=10, label="end")
    a.set_xlabel("arm1_joint psi1 [rad]")
    a.set_ylabel("arm2_joint psi2 [rad]")
    a.set_aspect("equal")
    a.legend(fontsize=7, loc="upper right")
    a.set_title(f"{plan.method}: {plan.loop_count} loops, model {plan.model}")
    b.plot(k["t"], k["psi3"], "k-", label="predicted psi3")
    if not math.isnan(plan.target_psi3):
        b.axhline(plan.target_psi3, color="r", ls="--", label="target")
    b.plot(k["t"], k["pos"][:, 0], "b-", lw=0.6, label="psi1")
    b.plot(k["t"], k["pos"][:, 1], "c-", lw=0.6, label="psi2")
    b.set_xlabel("t [s]")
    b.set_ylabel("[rad]")
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
