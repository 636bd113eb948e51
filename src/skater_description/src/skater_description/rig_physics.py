"""Rig physics outside the URDF (config/rig_physics.yaml), read and checked (no ROS needed).

The URDF holds the rig's bodies, limits and the free joint's kinetic Coulomb torque and viscous
damping. The rest of the "rig" physics (break-away ratio, Karnopp stick velocity, tether, shaft
tilt, rotor inertia, gravity) and the allowed range of every free-joint and rotor parameter live
in config/rig_physics.yaml, the one file that skater_sim and skater_planner.friction read.
Keys are skater_sim's ~physics option names ("free_joint/tilt_angle", "motor/rotor_inertia").
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Dict, Mapping, Optional

#: the file in this package's source tree (devel space) or its installed share directory
_HERE = os.path.dirname(os.path.abspath(__file__))
# the rig mode's parameters taken from the file as they are (rig_mode); the Coulomb and damping
# torques come from the URDF, the break-away torque is static_ratio x the Coulomb torque
_FROM_THE_FILE = (
    "free_joint/stick_velocity",
    "free_joint/tether_stiffness",
    "free_joint/tether_neutral",
    "free_joint/tilt_angle",
    "free_joint/tilt_direction",
    "motor/rotor_inertia",
    "gravity",
)


class RigPhysicsError(ValueError):
    """A rig-physics file or value that cannot be used; the message names the key and the limit."""


def default_path() -> str:
    """Path of config/rig_physics.yaml: the source tree next to this module, else the installed
    package (rospkg, imported only then)."""
    cand = os.path.normpath(os.path.join(_HERE, "..", "..", "config", "rig_physics.yaml"))
    if os.path.isfile(cand):
        return cand
    import rospkg  # installed layout only

    return os.path.join(rospkg.RosPack().get_path("skater_description"), "config", "rig_physics.yaml")


def _num(v: float) -> str:
    if abs(abs(v) - 2 * math.pi) < 1e-12:
        return ("-" if v < 0 else "") + "2 pi"
    return f"{v:g}"


@dataclass(frozen=True)
class Range:
    """Allowed values of one key: min..max, an end excluded when open; at_least: another key
    whose value is a further lower bound."""

    key: str
    lo: float
    hi: float
    unit: str
    lo_open: bool = False
    hi_open: bool = False
    at_least: str = ""

    def contains(self, v: float) -> bool:
        """True for a finite v inside the range (not checking at_least)."""
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            return False
        above = v > self.lo if self.lo_open else v >= self.lo
        below = v < self.hi if self.hi_open else v <= self.hi
        return above and below

    def text(self) -> str:
        """The range as written in messages, e.g. "(0, 1] rad/s"."""
        return f"{'(' if self.lo_open else '['}{_num(self.lo)}, {_num(self.hi)}{')' if self.hi_open else ']'}" + (
            f" {self.unit}" if self.unit and self.unit != "1" else ""
        )


@dataclass(frozen=True)
class RigPhysics:
    """config/rig_physics.yaml: the rig mode's values and the ranges, both keyed by option name."""

    rig: Dict[str, float]
    ranges: Dict[str, Range]
    path: str = ""
    #: the motor section, keyed "motor/<name>" like the options (torque_constant, back_emf,
    #: resistance, amp_gain, supply_voltage)
    motor: Dict[str, float] = field(default_factory=dict)

    def check(self, key: str, value: float, values: Optional[Mapping[str, float]] = None) -> None:
        """@throw RigPhysicsError naming the key, the value and the allowed range (and the key of
        an at_least bound from `values` when the value is below it)."""
        r = self.ranges.get(key)
        if r is None:
            raise RigPhysicsError(
                f"rig physics key '{key}' has no range in {self.path or 'rig_physics.yaml'}; "
                f"known: {sorted(self.ranges)}"
            )
        if not r.contains(value):
            raise RigPhysicsError(f"'{key}' = {value!r} must be in {r.text()}")
        if r.at_least and values is not None and r.at_least in values and value < values[r.at_least]:
            raise RigPhysicsError(
                f"'{key}' = {value!r} must be at least '{r.at_least}' = "
                f"{values[r.at_least]!r}" + (f" {r.unit}" if r.unit != "1" else "")
            )

    def rig_mode(self, friction: float, damping: float) -> Dict[str, float]:
        """skater_sim's "rig" mode free-joint and rotor parameters (skater_sim rigConfig) for the
        URDF's free_joint <dynamics friction="friction" damping="damping"> [N m, N m s/rad]:
        static_torque = static_ratio x friction; the rest from the file. Checked."""
        v = self.rig
        out = {
            "free_joint/coulomb_torque": float(friction),
            "free_joint/static_torque": v["free_joint/static_ratio"] * float(friction),
            "free_joint/damping": float(damping),
        }
        for key in _FROM_THE_FILE:
            out[key] = v[key]
        for key, val in out.items():
            self.check(key, val, out)
        return out


_cache: Dict[str, RigPhysics] = {}


def load(path: Optional[str] = None) -> RigPhysics:
    """Read and check a rig-physics file (default: the package's config/rig_physics.yaml; read
    once per path).  @throw RigPhysicsError naming the file and the bad entry."""
    import yaml

    path = os.path.abspath(path or default_path())
    if path in _cache:
        return _cache[path]
    try:
        with open(path, "r", encoding="utf-8") as f:
            data = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise RigPhysicsError(f"rig physics file '{path}' cannot be read: {e}") from e
    if not isinstance(data, dict) or not isinstance(data.get("rig"), dict) or not isinstance(data.get("ranges"), dict):
        raise RigPhysicsError(f"rig physics file '{path}': needs the mappings 'rig' and 'ranges'")
    ranges: Dict[str, Range] = {}
    for key, r in data["ranges"].items():
        if not isinstance(r, dict) or any(k not in r for k in ("min", "max", "unit")):
            raise RigPhysicsError(f"rig physics file '{path}': ranges/{key} needs min, max and unit")
        unknown = set(r) - {"min", "max", "unit", "min_open", "max_open", "at_least"}
        if unknown:
            raise RigPhysicsError(f"rig physics file '{path}': ranges/{key} has unknown entries {sorted(unknown)}")
        lo, hi = r["min"], r["max"]
        if (
            not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in (lo, hi))
            or not lo < hi
        ):
            raise RigPhysicsError(
                f"rig physics file '{path}': ranges/{key} min = {lo!r}, max = {hi!r} must be "
                f"finite numbers with min < max"
            )
        ranges[key] = Range(
            str(key),
            float(lo),
            float(hi),
            str(r["unit"]),
            bool(r.get("min_open", False)),
            bool(r.get("max_open", False)),
            str(r.get("at_least", "")),
        )
    for key, r in ranges.items():
        if r.at_least and r.at_least not in ranges:
            raise RigPhysicsError(f"rig physics file '{path}': ranges/{key} at_least '{r.at_least}' has no range")
    out = RigPhysics({}, ranges, path)
    need = ("free_joint/static_ratio",) + _FROM_THE_FILE
    missing = [k for k in need if k not in data["rig"]]
    if missing:
        raise RigPhysicsError(f"rig physics file '{path}': rig lacks {missing}")
    for key, v in data["rig"].items():
        if key not in need:
            raise RigPhysicsError(f"rig physics file '{path}': rig/{key} unknown; known: {list(need)}")
        try:
            out.check(key, v)
        except RigPhysicsError as e:
            raise RigPhysicsError(f"rig physics file '{path}', rig: {e}") from None
        out.rig[key] = float(v)
    motor_keys = ("torque_constant", "back_emf", "resistance", "amp_gain", "supply_voltage")
    motor = data.get("motor")
    if not isinstance(motor, dict) or sorted(motor) != sorted(motor_keys):
        raise RigPhysicsError(f"rig physics file '{path}': needs the mapping 'motor' with exactly {list(motor_keys)}")
    for key in motor_keys:
        try:
            out.check("motor/" + key, motor[key])
        except RigPhysicsError as e:
            raise RigPhysicsError(f"rig physics file '{path}', motor: {e}") from None
        out.motor["motor/" + key] = float(motor[key])
    _cache[path] = out
    return out
