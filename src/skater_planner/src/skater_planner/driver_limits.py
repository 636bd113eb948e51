"""The driver's script limits as the planner must respect them (no ROS needed).

The driver refuses a script that comes closer to a joint limit than its `script/position_margin`
(skater_driver ScriptLimits; its shipped config/driver.yaml equals the struct's default, a test
checks it). That parameter is the one home of the margin: the planner's `margin` defaults to it
and may only be larger (a smaller one plans scripts the driver rejects).
"""

from __future__ import annotations

import os
from typing import Optional

_HERE = os.path.dirname(os.path.abspath(__file__))


def driver_yaml_path() -> str:
    """skater_driver's config/driver.yaml: the source tree beside this package, else the
    installed package (rospkg, imported only then)."""
    cand = os.path.normpath(os.path.join(_HERE, "..", "..", "..", "skater_driver", "config", "driver.yaml"))
    if os.path.isfile(cand):
        return cand
    import rospkg  # installed layout only

    return os.path.join(rospkg.RosPack().get_path("skater_driver"), "config", "driver.yaml")


_cache: dict = {}


def script_margin(path: Optional[str] = None) -> float:
    """The driver's script/position_margin [rad] from its shipped config (read once per path).
    @throw ValueError naming the file when it has no such finite number."""
    import yaml

    path = os.path.abspath(path or driver_yaml_path())
    if path not in _cache:
        try:
            with open(path, "r", encoding="utf-8") as f:
                data = yaml.safe_load(f)
            v = data["script"]["position_margin"]
        except (OSError, yaml.YAMLError, KeyError, TypeError) as e:
            raise ValueError(f"driver config '{path}' has no script/position_margin: {e}") from e
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v == v or v < 0:
            raise ValueError(f"driver config '{path}': script/position_margin = {v!r} is not a margin [rad]")
        _cache[path] = float(v)
    return _cache[path]


def check_margin(margin: float, driver_margin: float, source: str) -> None:
    """@throw ValueError when the planner's margin is below the driver's (its scripts would be
    refused), naming both values and where the driver's came from."""
    if margin < driver_margin:
        raise ValueError(
            f"planner margin {margin:g} rad is below the driver's script/position_margin "
            f"{driver_margin:g} rad ({source}): the driver would refuse its scripts; "
            f"leave the planner's margin unset (it takes the driver's) or raise it"
        )
