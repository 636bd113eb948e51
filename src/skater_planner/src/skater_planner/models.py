"""Loading the skater model for the planner: the rig's URDF -> k_ij -> SkaterSystem.

The URDF is the one home of the physical numbers (skater_description); nothing is copied here.
"""

from __future__ import annotations

import os
from typing import Optional, Tuple

from skater_description import model as _model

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


def load_system(mode: str = "pinned", urdf: Optional[str] = None, override: Optional[str] = None):
    """(rig, SkaterSystem) for inertia model `mode` (pinned | free) or a k_ij override YAML.
    @throw skater_description.model.ModelError naming the bad element."""
    if mode not in MODELS and override is None:
        raise _model.ModelError(f"inertia model '{mode}' unknown; use one of {MODELS}")
    rig = _model.load_rig(urdf or default_urdf())
    k = _model.load_k(override=override) if override else _model.inertia_coefficients(rig, mode)
    name = f"override:{override}" if override else mode
    return rig, SkaterSystem(k, name)


def make_planner(mode: str = "pinned", urdf: Optional[str] = None, override: Optional[str] = None,
                 **config) -> Tuple[Planner, object]:
    """Planner for the rig's URDF (limits from it) with validated config overrides."""
    rig, sysm = load_system(mode, urdf, override)
    return Planner(sysm, PlannerConfig.from_rig(rig, **config), sysm.name), rig
