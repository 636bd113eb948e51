"""ROS-free check of a running ROS graph against the nodes and topics a launch file would add.

replay.launch starts robot_state_publisher, the ghost's second one, view_helpers and rosbag play
(with /clock). Beside a live rig the master shuts the running nodes of the same names down ("new
node registered with same name") and /joint_states and /clock get two publishers. The
`replay_guard` script asks the master for its system state and refuses, naming each clash;
this module is the rule, tested without a master.
"""

from __future__ import annotations

from typing import Iterable, List, Sequence, Tuple

# getSystemState's answer: [publishers, subscribers, services], each [[name, [node, ...]], ...]
SystemState = Sequence[Sequence[Tuple[str, Sequence[str]]]]


def graph_nodes(state: SystemState) -> List[str]:
    """Every node the master lists as a publisher, subscriber or service provider, sorted."""
    nodes = set()
    for section in state:
        for _, members in section:
            nodes.update(members)
    return sorted(nodes)


def clashes(state: SystemState, nodes: Iterable[str], topics: Iterable[str], live_nodes: Iterable[str]) -> List[str]:
    """Why a graph with `nodes` publishing `topics` cannot start beside `state`: one line each.

    @param state the master's getSystemState answer
    @param nodes the node names the launch file would start (a running one of the same name is
           shut down by the master)
    @param topics the topics it would publish (a running publisher of one makes two sources)
    @param live_nodes nodes whose presence alone means a live rig (/skater_driver)
    @return [] when nothing clashes
    """
    running = set(graph_nodes(state))
    publishers = {name: sorted(members) for name, members in state[0]} if state else {}
    out = []
    for n in sorted(set(live_nodes)):
        if n in running:
            out.append(f"node {n} is running (a live rig)")
    for n in sorted(set(nodes) - set(live_nodes)):
        if n in running:
            out.append(
                f"node {n} is running (the replay would start one of the same name: the master shuts the "
                "running one down)"
            )
    for t in sorted(set(topics)):
        if publishers.get(t):
            out.append(f"topic {t} is published by {', '.join(publishers[t])} (the replay would be a second publisher)")
    return out
