"""The interface box's protocol figures the planner needs, read from its one written spec,
skater_can's dbc/skater_box.dbc (no ROS needed): the control cycle (the Command frame's
GenMsgCycleTime; skater_can::kCommandPeriod) and the motor set-point range (the Command frame's
Setpoint1 signal, in volts; skater_can::kSetpointMax * kDacVoltsPerCount)."""

from __future__ import annotations

import os
import re
from functools import lru_cache
from typing import Optional

_HERE = os.path.dirname(os.path.abspath(__file__))


def dbc_path() -> str:
    """skater_can/dbc/skater_box.dbc: the source tree next to this package, else the installed one."""
    cand = os.path.normpath(os.path.join(_HERE, "..", "..", "..", "skater_can", "dbc", "skater_box.dbc"))
    if os.path.isfile(cand):
        return cand
    import rospkg  # installed layout only

    return os.path.join(rospkg.RosPack().get_path("skater_can"), "dbc", "skater_box.dbc")


@lru_cache(maxsize=4)
def _text(path: str) -> str:
    with open(path, encoding="utf-8") as f:
        return f.read()


def _command(text: str, path: str):
    m = re.search(r"^BO_ (\d+) Command:.*?(?=^BO_ |\Z)", text, re.M | re.S)
    if m is None:
        raise ValueError(f"{path}: no Command frame (BO_ ... Command:)")
    return m.group(1), m.group(0)


def command_period(path: Optional[str] = None) -> float:
    """The box's control cycle [s] (the Command frame's GenMsgCycleTime, ms).  @throw ValueError."""
    path = path or dbc_path()
    text = _text(path)
    frame, _ = _command(text, path)
    m = re.search(rf'^BA_ "GenMsgCycleTime" BO_ {frame} ([0-9.eE+-]+);', text, re.M)
    if m is None:
        raise ValueError(f"{path}: no GenMsgCycleTime for the Command frame {frame}")
    return float(m.group(1)) * 1e-3


def setpoint_max_voltage(path: Optional[str] = None) -> float:
    """Largest |motor set-point| the Command frame can carry [V] (Setpoint1's physical range, the
    12-bit DAC's largest code).  @throw ValueError."""
    path = path or dbc_path()
    text = _text(path)
    _, body = _command(text, path)
    m = re.search(r'SG_ Setpoint1 : [^\[]*\[([0-9.eE+-]+)\|([0-9.eE+-]+)\] "V"', body)
    if m is None:
        raise ValueError(f"{path}: no Setpoint1 signal in volts in the Command frame")
    return min(abs(float(m.group(1))), abs(float(m.group(2))))
