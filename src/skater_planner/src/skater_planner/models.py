"""Loading the skater model for the planner: the rig's URDF -> k_ij -> SkaterSystem.

The URDF is the one home of the physical numbers (skater_description); nothing is copied here.
"""

from __future__ import annotations

import os
from typing import Optional, Tuple

from skater_description import model as _model

from . import inputs
from .planner import Planner, PlannerConfig
from .systems import SkaterSystem

MODELS = ("pinned", "free")


def default_urdf() -> str:
    """Path of skater_description/urdf/skater.urdf (source tree, else rospkg lookup)."""
    here = os.path.dirname(os.path.abspath(__file__))
    cand = os.path.normpath(os.path.join(here, "..", "..", "..", "skater_description", "urdf", "skater.urdf"))
    if os.path.isfile(cand):
        return cand
    import rospkg  # no master needed

    return os.path.join(rospkg.RosPack().get_path("skater_description"), "urdf", "skater.urdf")


def check_input_file(path: str, what: str) -> str:
    """path if it names a readable regular file. @throw ModelError naming `what` and the path."""
    try:
        return inputs.check_input_file(path, what)
    except inputs.InputError as e:
        raise _model.ModelError(str(e)) from None


def load_k_override(path: str):
    """k_ij from a YAML file {k: {k11: ..., ..., k33: ...}} (or the six keys at the top level),
    e.g. skater_description/config/memo_rig_k.yaml.
    @throw ModelError naming the file and what is wrong with it (missing, not YAML, not a
    mapping, a missing or non-numeric k_ij: inputs.read_k_override; mass matrix not positive
    definite)."""
    try:
        data = inputs.read_k_override(path)
    except inputs.InputError as e:
        raise _model.ModelError(str(e)) from None
    try:
        return _model.k_from_mapping(data, source=f"override:{path}")
    except _model.ModelError as e:
        raise _model.ModelError(f"k_ij override '{path}': {e}") from None


def load_system(mode: str = "pinned", urdf: Optional[str] = None, override: Optional[str] = None):
    """(rig, SkaterSystem) for inertia model `mode` (pinned | free) or a k_ij override YAML.
    @throw skater_description.model.ModelError naming the bad file or element."""
    if mode not in MODELS and override is None:
        raise _model.ModelError(f"inertia model '{mode}' unknown; use one of {MODELS}")
    if urdf is None:
        path = default_urdf()
    elif isinstance(urdf, str) and urdf.lstrip().startswith("<"):  # the XML text itself
        path = urdf
    else:
        try:
            path = inputs.check_urdf_xml(urdf)  # well-formed, <robot>: before the URDF parser
        except inputs.InputError as e:
            raise _model.ModelError(str(e)) from None
    try:
        rig = _model.load_rig(path)
    except (OSError, UnicodeDecodeError) as e:
        raise _model.ModelError(f"URDF '{urdf}': cannot read it ({e})") from None
    except _model.ModelError as e:
        raise _model.ModelError(f"URDF '{urdf}': {e}" if isinstance(urdf, str) and path == urdf else str(e)) from None
    k = load_k_override(override) if override is not None else _model.inertia_coefficients(rig, mode)
    name = f"override:{override}" if override else mode
    return rig, SkaterSystem(k, name)


def make_planner(
    mode: str = "pinned", urdf: Optional[str] = None, override: Optional[str] = None, **config
) -> Tuple[Planner, object]:
    """Planner for the rig's URDF (limits from it) with validated config overrides."""
    rig, sysm = load_system(mode, urdf, override)
    return Planner(sysm, PlannerConfig.from_rig(rig, **config), sysm.name), rig
