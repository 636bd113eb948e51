"""Executable reconstruction of the memo's printed k_ij (Walsh & Sastry, UCB/ERL M91/35).

The memo prints two parameter sets for Prop. 2 (eq. 2.5): the LYMPH rig (sec. 4.1) and the
symmetric planar skater of App. D. Neither follows from the memo's own data with the correct
formulas (doc/model.md, "Comparison with the memo"). This module states, as code, the hypotheses
about how the memo computed them, so that test/test_memo_k.py can assert which printed figures the
hypotheses reproduce to printing precision, which they do not, and that our model differs.

Every hypothesis is evaluated with model.inertia_coefficients() itself, fed the inputs that the
memo (by hypothesis) used: the memo's errors are in the inputs and in one sign, not in a second
copy of the formulas. The printed values are read from config/memo_*.yaml (their one home) with
the precision they were printed to; the rig's masses and lengths come from the URDF.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Dict, Optional, Tuple

import numpy as np

from skater_description import model

KEYS = ("k11", "k12", "k13", "k22", "k23", "k33")
_HERE = os.path.dirname(os.path.abspath(__file__))
#: source tree and installed share/ layouts
_PKG_CANDIDATES = (
    os.path.join(_HERE, "..", ".."),
    os.path.join(_HERE, "..", "..", "..", "..", "share", "skater_description"),  # from lib/python3/dist-packages
)


def package_file(*parts: str) -> str:
    """Path of a file of the skater_description package (source tree, or via rospkg)."""
    for base in _PKG_CANDIDATES:
        p = os.path.join(base, *parts)
        if os.path.exists(p):
            return os.path.normpath(p)
    import rospkg  # only when neither layout is next to this module

    return os.path.join(rospkg.RosPack().get_path("skater_description"), *parts)


# --------------------------------------------------------------------------------------------
# The printed values, with their printing precision


@dataclass(frozen=True)
class Printed:
    """A printed number: its value and the number of decimals it was printed with."""

    text: str

    @property
    def value(self) -> float:
        return float(self.text)

    @property
    def decimals(self) -> int:
        t = self.text.lstrip("+-")
        return len(t.split(".")[1]) if "." in t else 0

    def agrees(self, x: float) -> bool:
        """True if x prints as this number, rounded or truncated to the same decimals.

        Truncation is allowed because the memo truncates elsewhere (App. B: M22 = 12.5 + 2 * 22.2
        * 0.25 + 8.88 = 32.48 is printed 32.4).
        """
        q = 10**self.decimals
        v = self.value
        rounded = abs(x - v) <= 0.5 / q * (1 + 1e-9)
        truncated = math.copysign(math.floor(abs(x) * q + 1e-9) / q, x) == v
        return rounded or truncated


def printed_set(yaml_file: str) -> Dict[str, Printed]:
    """The k_ij of a config/memo_*.yaml file as printed (strings kept, so precision is known)."""
    import yaml

    with open(yaml_file, "r", encoding="utf-8") as f:
        root = yaml.compose(f.read())
    nodes = {k.value: v for k, v in root.value}
    k_node = nodes.get("k", root)
    out = {k.value: Printed(v.value) for k, v in k_node.value}
    missing = [k for k in KEYS if k not in out]
    if missing:
        raise model.ModelError(f"{yaml_file}: printed set lacks {missing}")
    return out


def printed_rig() -> Dict[str, Printed]:
    """Sec. 4.1's printed rig set (config/memo_rig_k.yaml)."""
    return printed_set(package_file("config", "memo_rig_k.yaml"))


def printed_example2() -> Dict[str, Printed]:
    """App. D's printed set (config/memo_example2_k.yaml)."""
    return printed_set(package_file("config", "memo_example2_k.yaml"))


# --------------------------------------------------------------------------------------------
# The rig's data as the memo gives it (read from the URDF, which encodes exactly those data)


@dataclass(frozen=True)
class RigParts:
    """The memo's sec. 4.1 data, per part [kg, m]: brass weight, bare arm, motor, bare middle."""

    m_weight: float
    x_weight: float  #: weight's centre of mass from the arm pivot
    m_bar: float
    m_motor: float
    m_plate: float
    r: float  #: free joint to arm pivot
    weight_izz: float  #: URDF's own-axis inertia of the weight (our cylinder assumption)

    @property
    def m_arm(self) -> float:
        return self.m_weight + self.m_bar

    @property
    def m_middle(self) -> float:
        return self.m_plate + 2 * self.m_motor

    @property
    def m_total(self) -> float:
        return 2 * self.m_arm + self.m_middle


def rig_parts(urdf: Optional[str] = None) -> RigParts:
    """Read the memo's per-part data from the URDF (links arm1, arm1_weight, motor1, middle_body)."""
    from urdf_parser_py.urdf import URDF

    path = urdf or package_file("urdf", "skater.urdf")
    robot = URDF.from_xml_file(path)
    link = robot.link_map
    joint = robot.joint_map
    try:
        return RigParts(
            m_weight=float(link["arm1_weight"].inertial.mass),
            x_weight=float(joint["arm1_weight_mount"].origin.xyz[0]),
            m_bar=float(link["arm1"].inertial.mass),
            m_motor=float(link["motor1"].inertial.mass),
            m_plate=float(link["middle_body"].inertial.mass),
            r=abs(float(joint["arm1_joint"].origin.xyz[0])),
            weight_izz=float(link["arm1_weight"].inertial.inertia.izz),
        )
    except (KeyError, AttributeError) as e:
        raise model.ModelError(f"{path}: lacks the part {e} that memo_check reads") from e


def symmetric_rig(m_arm: float, d: float, i_arm: float, m_mid: float, i_mid: float, r: float) -> model.Rig:
    """A symmetric skater in the folded home (arms point inward, as our URDF and the memo's k12 < 0).

    Pivots at x = -r (arm 1) and +r (arm 2); arm centres of mass |d| from the pivots; i_* are the
    inertias that model.inertia_coefficients() adds as 'about the centre of mass' [kg m^2].
    """
    arm1 = model.PlanarBody("arm1", m_arm, np.array([d, 0.0]), i_arm, np.array([-r, 0.0]))
    arm2 = model.PlanarBody("arm2", m_arm, np.array([-d, 0.0]), i_arm, np.array([r, 0.0]))
    mid = model.PlanarBody("middle", m_mid, np.zeros(2), i_mid, np.zeros(2))
    return model.Rig(arm1, mid, arm2, {}, model.FreeJointDynamics(0.0, 0.0))


# --------------------------------------------------------------------------------------------
# Hypothesis R: how the memo computed the rig's k_ij


def fit_bar_com(parts: RigParts, k13_printed: float) -> float:
    """Bar centre of mass [m from the pivot] that makes eps13 |d|^2 = |k13| (App. A/C, free).

    |k13| = (m_arm |d|)^2 / m depends on the arm only through its first moment about the pivot,
    m_weight x_weight + m_bar x_bar; this solves for x_bar (one number, one unknown).
    """
    first_moment = math.sqrt(abs(k13_printed) * parts.m_total)
    return (first_moment - parts.m_weight * parts.x_weight) / parts.m_bar


def arm_pivot_inertia_point_masses(parts: RigParts, x_bar: float, weight_own_izz: float = 0.0) -> float:
    """Arm inertia about its pivot [kg m^2]: weight and bar as point masses (+ weight's own spin)."""
    return parts.m_weight * parts.x_weight**2 + parts.m_bar * x_bar**2 + weight_own_izz


def memo_rig_hypothesis(
    parts: RigParts, x_bar: float, weight_own_izz: float = 0.0, middle_izz: float = 0.0
) -> model.KCoefficients:
    """Hypothesis R for sec. 4.1's k_ij.

    R1  free-floating formulas (App. A, eq. 6.1 / App. C) with the memo's part masses, motors on
        the middle body: m_arm = weight + bar, m_middle = plate + 2 motors;
    R2  the arm's inertia taken about its PIVOT where the formula needs it about its centre of
        mass (so m |d|^2 is counted twice), as App. B does (J11 = 13.5 = m L^2/3 for a 40 kg, 1 m
        arm, and M11 = 21.3 = J11 + (eps12 + eps13) |d1|^2); arm = point masses;
    R3  k13 with App. C's printed sign, J39 = +eps13 d1 d3 (eq. in App. C), where the derivation
        (App. A, the -eps13 (d1 x)' R13 (d3 x) entry of J) gives -eps13 d1.d3.
    """
    m1 = parts.m_arm
    d = (parts.m_weight * parts.x_weight + parts.m_bar * x_bar) / m1
    j_pivot = arm_pivot_inertia_point_masses(parts, x_bar, weight_own_izz)
    # R2: the pivot inertia goes where the formula expects the inertia about the centre of mass
    rig = symmetric_rig(m1, d, j_pivot, parts.m_middle, middle_izz, parts.r)
    k = model.inertia_coefficients(rig, "free")  # R1
    v = k.as_dict()
    v["k13"] = -v["k13"]  # R3
    return model.KCoefficients(**v, source="memo hypothesis R")


def rig_k11_residual(parts: RigParts, printed: Dict[str, Printed]) -> Tuple[float, float]:
    """(x_bar fitted from k13, printed k11 - hypothesis R's k11 without the weight's own spin)."""
    x_bar = fit_bar_com(parts, printed["k13"].value)
    k = memo_rig_hypothesis(parts, x_bar)
    return x_bar, printed["k11"].value - k.k11


def arm_com_inertia_upper_bound(parts: RigParts, x_bar: float, reach: float, weight_radius: float) -> float:
    """Largest arm inertia about its own centre of mass [kg m^2] for any plausible arm.

    Weight at x_weight spinning as a solid disc of radius <= weight_radius; the bar's mass anywhere
    in [0, reach] with first moment m_bar x_bar, whose largest second moment is m_bar x_bar reach
    (mass split between 0 and reach).
    """
    m1 = parts.m_arm
    d = (parts.m_weight * parts.x_weight + parts.m_bar * x_bar) / m1
    j_pivot = parts.m_weight * parts.x_weight**2 + 0.5 * parts.m_weight * weight_radius**2 + parts.m_bar * x_bar * reach
    return j_pivot - m1 * d * d


def middle_inertia_needed(parts: RigParts, k22: float, motors_on_arms: bool = False) -> float:
    """J2 [kg m^2] that k22 = J2 + r^2 (2 eps12 + 4 eps13) (= J2 + 2 m_arm r^2, symmetric) needs."""
    m_arm = parts.m_arm + (parts.m_motor if motors_on_arms else 0.0)
    return k22 - 2.0 * m_arm * parts.r**2


def middle_inertia_upper_bound(parts: RigParts, plate_reach: float, motor_radius: float) -> float:
    """Largest middle-body inertia about the free joint [kg m^2] for any plausible layout.

    Motors centred on the arm pivots, each a solid cylinder of radius <= motor_radius; the plate's
    whole mass at distance plate_reach from the free joint.
    """
    return 2 * parts.m_motor * (parts.r**2 + 0.5 * motor_radius**2) + parts.m_plate * plate_reach**2


def k22_copy_observation(parts: RigParts, x_bar: float = 0.15) -> float:
    """Observation, not an explanation: hypothesis R's k11 (bar at 0.15 m) + 2 m_arm r^2.

    This equals the printed k22 to its printed precision, i.e. printed k22 is what one gets with
    the arm's J1 + (eps12 + eps13)|d|^2 in place of the middle body's J2 (a copy slip?). The same
    k11 (0.013794) is not the printed k11 (0.013825), so this stays a conjecture.
    """
    return memo_rig_hypothesis(parts, x_bar).k11 + 2.0 * parts.m_arm * parts.r**2


# --------------------------------------------------------------------------------------------
# Example 2 (App. D): three 10 kg, 1 m square tubes, free-floating, r1 = d1 = (-1/2, 0, 0)


@dataclass(frozen=True)
class Example2:
    """App. D's stated data: tube mass [kg] and length [m]; r_i, d_i as App. B (|r| = |d| = L/2)."""

    m: float = 10.0
    length: float = 1.0


def example2_hypothesis(ex: Example2 = Example2(), j_tube: float = 0.25) -> model.KCoefficients:
    """Hypothesis D for App. D's printed k_ij (folded home, so that k12 < 0 as printed).

    D1  |d| = L (the full tube length: the tip, or the centre of mass measured from the middle
        body's centre) instead of L/2, |r| = L/2;
    D2  J = 0.25 kg m^2 for every tube (not the in-plane inertia of a 10 kg, 1 m tube: 0.83 about
        its centre, 3.33 about its end; numerically |r|^2 in m^2, or m a^2/3 about the tube's own
        long axis for a thin-walled square section of side a = 0.27 m);
    D3  correct free-floating formulas and signs otherwise.
    """
    rig = symmetric_rig(ex.m, ex.length, j_tube, ex.m, j_tube, ex.length / 2)
    k = model.inertia_coefficients(rig, "free")
    return model.KCoefficients(**k.as_dict(), source="memo hypothesis D")


def tube_izz(ex: Example2, side: float = 0.0) -> float:
    """In-plane inertia of a thin-walled square tube about its centre [kg m^2]: m (L^2/12 + a^2/6)."""
    return ex.m * (ex.length**2 / 12.0 + side**2 / 6.0)


def example2_correct(ex: Example2 = Example2(), side: float = 0.0, folded: bool = False) -> model.KCoefficients:
    """App. D with its stated geometry: arms' centres of mass L/2 from the joints, tube inertia
    about its centre (side = wall side of the square section [m], 0 = thin rod).

    folded=False is App. B's home r1 = d1 (arms pointing outward, k12 > 0); folded=True points
    the arms inward (k12, k23 change sign; k11, k13, k22 do not).
    """
    j = tube_izz(ex, side)
    half = ex.length / 2
    if folded:
        rig = symmetric_rig(ex.m, half, j, ex.m, j, half)
    else:
        arm1 = model.PlanarBody("arm1", ex.m, np.array([-half, 0.0]), j, np.array([-half, 0.0]))
        arm2 = model.PlanarBody("arm2", ex.m, np.array([half, 0.0]), j, np.array([half, 0.0]))
        mid = model.PlanarBody("middle", ex.m, np.zeros(2), j, np.zeros(2))
        rig = model.Rig(arm1, mid, arm2, {}, model.FreeJointDynamics(0.0, 0.0))
    return model.KCoefficients(**model.inertia_coefficients(rig, "free").as_dict(), source="App. D corrected")


def coupling_sign(k: Dict[str, float]) -> float:
    """sign(k12 k13 k23): +1 for every skater whose pivots lie on either side of the middle
    body's centre of mass on the home axis, whatever the home orientation of each arm
    (re-homing an arm by pi flips two of the three factors)."""
    return math.copysign(1.0, k["k12"] * k["k13"] * k["k23"])


def report() -> str:
    """The comparison table of doc/model.md, computed (python3 -m skater_description.memo_check)."""
    parts = rig_parts()
    rig = model.load_rig(package_file("urdf", "skater.urdf"))
    ours = {m: model.inertia_coefficients(rig, m) for m in model.MODES}
    pr, pe = printed_rig(), printed_example2()
    x_bar, res = rig_k11_residual(parts, pr)
    hyp = memo_rig_hypothesis(parts, x_bar, middle_izz=rig.middle.izz)
    hyp_own = memo_rig_hypothesis(parts, x_bar, weight_own_izz=res, middle_izz=rig.middle.izz)
    hyp_d = example2_hypothesis()
    cor_d = example2_correct()
    cor_df = example2_correct(folded=True)
    lines = [
        "rig [kg m^2]   pinned      free        printed     hyp R       hyp R+own",
    ]
    for key in KEYS:
        lines.append(
            f"{key:8s} {ours['pinned'].as_dict()[key]:11.6f} {ours['free'].as_dict()[key]:11.6f} "
            f"{pr[key].text:>11s} {hyp.as_dict()[key]:11.6f} {hyp_own.as_dict()[key]:11.6f}"
        )
    lines.append(
        f"hyp R: bar centre of mass fitted from k13: {x_bar:.5f} m; k11 residual {res:.3e} kg m^2 "
        f"(= 1/2 m_w R^2 with R = {math.sqrt(2 * res / parts.m_weight) * 100:.2f} cm)"
    )
    lines.append(
        f"k22 needs J2 = {middle_inertia_needed(parts, pr['k22'].value):.6f} kg m^2 "
        f"(plausible <= {middle_inertia_upper_bound(parts, 0.2, 0.05):.6f}); "
        f"k11_R(0.15) + 2 m r^2 = {k22_copy_observation(parts):.7f}"
    )
    lines.append("App. D [kg m^2] printed     hyp D       correct(out) correct(folded)")
    for key in KEYS:
        lines.append(
            f"{key:8s} {pe[key].text:>11s} {hyp_d.as_dict()[key]:11.4f} "
            f"{cor_d.as_dict()[key]:11.4f} {cor_df.as_dict()[key]:11.4f}"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    print(report())
