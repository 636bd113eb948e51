"""Cheap checks of the planner's input files, before any model or table is built (issue 16 part 5).

Standard library and PyYAML only (no NumPy, SciPy or URDF parser): a command line tool refuses a
bad file in the time Python takes to start.  What needs the model (the URDF's bodies and limits,
a k_ij set's positive-definite mass matrix) is checked where the model is built
(skater_description.model, skater_planner.models); these checks come first, not instead.
"""

from __future__ import annotations

import math
import os
from typing import Dict

K_KEYS = ("k11", "k12", "k13", "k22", "k23", "k33")


class InputError(ValueError):
    """A bad input file; the message names the file and what is wrong with it."""


def check_input_file(path: str, what: str) -> str:
    """path if it names a readable regular file. @throw InputError naming `what` and the path."""
    if not isinstance(path, str) or not path:
        raise InputError(f"{what} {path!r}: give a file name")
    if not os.path.exists(path):
        raise InputError(f"{what} '{path}' does not exist")
    if os.path.isdir(path):
        raise InputError(f"{what} '{path}' is a directory, not a file")
    if not os.access(path, os.R_OK):
        raise InputError(f"{what} '{path}' is not readable")
    return path


def read_k_override(path: str) -> Dict[str, float]:
    """The six k_ij of a YAML file {k: {k11: ..., ..., k33: ...}} (or the six keys at the top
    level), e.g. skater_description/config/memo_rig_k.yaml, as finite floats.
    @throw InputError naming the file and what is wrong: missing, not YAML, not a mapping, a
    k_ij missing, not a number or not finite.  (Whether they make a positive-definite mass
    matrix is skater_description.model.k_from_mapping's check.)"""
    import yaml

    check_input_file(path, "k_ij override")
    try:
        with open(path, "r", encoding="utf-8") as f:
            data = yaml.safe_load(f)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"k_ij override '{path}': cannot read it ({e})") from None
    except yaml.YAMLError as e:
        raise InputError(f"k_ij override '{path}' is not valid YAML ({e})") from None
    if isinstance(data, dict) and "k" in data:
        data = data["k"]
    if not isinstance(data, dict):
        raise InputError(
            f"k_ij override '{path}': expected a mapping with k11 k12 k13 k22 k23 k33 "
            f"(or k: {{...}}), got {type(data).__name__} {str(data)[:60]!r}"
        )
    for key, v in data.items():
        if key in K_KEYS and (isinstance(v, bool) or not isinstance(v, (int, float))):
            raise InputError(f"k_ij override '{path}': {key} = {v!r} is not a number")
    missing = [k for k in K_KEYS if k not in data]
    if missing:
        raise InputError(f"k_ij override '{path}': k_ij override lacks {missing}")
    bad = [k for k in K_KEYS if not math.isfinite(float(data[k]))]
    if bad:
        raise InputError(f"k_ij override '{path}': {', '.join(f'{k} = {data[k]!r}' for k in bad)} not finite")
    return {k: float(data[k]) for k in K_KEYS}


def check_urdf_xml(path: str) -> str:
    """path if the file is well-formed XML whose root element is <robot>.
    @throw InputError naming the file and, for XML that does not parse, the line and column."""
    import xml.etree.ElementTree as ET

    check_input_file(path, "URDF")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:  # "unclosed token: line 1, column 0"
        raise InputError(f"URDF '{path}' is not well-formed XML: {e}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"URDF '{path}': cannot read it ({e})") from None
    if root.tag != "robot":
        raise InputError(f"URDF '{path}': the root element is <{root.tag}>, not <robot>")
    return path
