#!/usr/bin/env python3
"""The C++ planar model (planar_model.h) against skater_description.model over random URDFs.

N random but valid rigs (masses, centres of mass on the home x axis, full inertia tensors in
rotated inertial frames, fixed child links, pivots, limits inside (0, 2 pi), free-joint
dynamics) and one random rig per validation rule broken once. The C++ side is the printer
print_planar_model (test/print_planar_model.cpp, built with this package's tests); the Python
side is called in-process. Both read the same URDF text: nothing is copied.

Bounds: the arm limits and the free joint's dynamics are numbers as parsed: equal. The rest
within REL = 16 eps (3.6e-15) of its natural scale: urdfdom turns each rpy into a quaternion and
Eigen that into a matrix, Python builds the rpy matrix directly, so rotation entries differ by an
ulp or two, and a body's izz and centre of mass pass through up to three rotations (inertial
frame, fixed joint, arm joint) and the parallel-axis sum (the worst seen is on the results
page, doc/results/README.md, which this test's print feeds). Scales: |v| for masses, izz and
vectors; k_ii for the diagonal k_ij and M_ii, and sqrt(k_ii k_jj), which bounds |k_ij| by
positive definiteness, for the off-diagonal; a_j the sum of |M_ij| over its column; b_j that
error propagated through -a_j / (a1 + a2 + a3). Error
messages must be identical strings, except the eigenvalues of an inertia tensor that a message
lists: two eigensolvers (LAPACK's, Eigen's) may differ in the last ulp, so those are compared to
REL of the largest. Rules where the C++ twin still says something else are KNOWN_DIVERGENCES.
"""

import math
import os
import re
import subprocess
import tempfile
import unittest

import numpy as np

from skater_description import model

N_VALID = 200
N_SHAPES = 5
SEED = int(os.environ.get("SKATER_CROSSLANG_SEED", "14"))  # another seed: another 200 rigs
EPS = 2.0**-52
REL = 16 * EPS  # [1] 3.6e-15, see the module docstring
#: rule -> what the C++ twin does instead (reported in issue 14; each must still differ, so that
#: the entry is removed when the C++ side is fixed)
KNOWN_DIVERGENCES = {
    "limit missing": "urdfdom refuses a revolute joint without <limit> while parsing: 'robot description "
    "does not parse as URDF: urdfdom rejected it (see its log)'",
    "inertia not finite": 'urdfdom reads izz="inf" as no inertia (all zero): \'not positive definite '
    "(eigenvalues [0.0, 0.0, 0.0])'",
}

HERE = os.path.dirname(os.path.abspath(__file__))


def printer_path() -> str:
    """print_planar_model in the devel/install space of this workspace (CMAKE_PREFIX_PATH)."""
    for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        p = os.path.join(d, "lib", "skater_description", "print_planar_model")
        if d and os.access(p, os.X_OK):
            return p
    raise RuntimeError(
        "print_planar_model is not built: CMAKE_PREFIX_PATH has no lib/skater_description/"
        "print_planar_model (catkin_make, then source devel/setup.bash)"
    )


def f(x: float) -> str:
    return repr(float(x))


def rpy_text(rpy) -> str:
    return " ".join(f(a) for a in rpy)


def random_inertia(rng, scale: float, rotate: bool = True):
    """(ixx, ixy, ixz, iyy, iyz, izz) of a physical body: principal moments satisfying the
    triangle inequality with margin, in a randomly rotated frame."""
    a, b, c = rng.uniform(0.2, 1.0, 3) * scale
    p = np.array([a + b, b + c, a + c])  # sums of two of three positive numbers: a triangle
    if rotate:
        R = model._rpy_matrix(rng.uniform(-math.pi, math.pi, 3))
        I = R @ np.diag(p) @ R.T
    else:
        I = np.diag(p)
    return I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2]


def inertial(mass, xyz, rpy, I) -> str:
    ixx, ixy, ixz, iyy, iyz, izz = I
    return (
        f'<inertial><origin xyz="{" ".join(f(v) for v in xyz)}" rpy="{rpy_text(rpy)}"/>'
        f'<mass value="{f(mass)}"/><inertia ixx="{f(ixx)}" ixy="{f(ixy)}" ixz="{f(ixz)}" iyy="{f(iyy)}" '
        f'iyz="{f(iyz)}" izz="{f(izz)}"/></inertial>'
    )


class RandomRig:
    """The parameters of one random valid rig; urdf() writes it, with an optional single edit."""

    def __init__(self, rng, full: bool = False):
        """full: every optional part (motors, weights) present (for the broken variants)."""
        self.rng = rng
        u = rng.uniform
        self.free_type = rng.choice(["continuous", "revolute"])
        self.friction, self.damping = u(0, 1e-3), u(0, 1e-4)
        if rng.random() < 0.2:
            self.friction = 0.0
        self.links = {}
        # middle body: its own inertial at a com on the x axis (+ z), a motor on a fixed joint at each pivot
        self.r1, self.r3 = -u(0.05, 0.3), u(0.05, 0.3)
        self.links["middle_body"] = (
            u(0.05, 0.5),
            (u(-0.05, 0.05), 0.0, u(-0.02, 0.02)),
            tuple(u(-3, 3, 3)),
            random_inertia(rng, 1e-3),
        )
        self.motors = []
        for name, x in (("motor1", self.r1), ("motor2", self.r3)):
            if full or rng.random() < 0.8:
                self.motors.append((name, (x, 0.0, u(-0.05, 0.0)), (0.0, 0.0, u(-3, 3))))
                self.links[name] = (u(0.05, 0.4), (0.0, 0.0, 0.0), tuple(u(-3, 3, 3)), random_inertia(rng, 1e-4))
        # arms: yaw 0 or pi at the pivot; a bar and an optional weight on a fixed joint along its x axis
        self.arms = []
        for j, link, pivot in (("arm1_joint", "arm1", self.r1), ("arm2_joint", "arm2", self.r3)):
            yaw = float(rng.choice([0.0, math.pi]))
            lo = u(1e-3, 3.0)
            hi = u(lo + 1e-3, 2 * math.pi - 1e-3)
            self.arms.append((j, link, (pivot, 0.0, u(0, 0.02)), yaw, lo, hi, u(0.1, 20), u(0.01, 5)))
            self.links[link] = (u(0.01, 0.2), (u(-0.1, 0.25), 0.0, 0.0), tuple(u(-3, 3, 3)), random_inertia(rng, 1e-4))
            if full or rng.random() < 0.7:
                self.links[link + "_weight"] = (
                    u(0.05, 0.5),
                    (0.0, 0.0, 0.0),
                    tuple(u(-3, 3, 3)),
                    random_inertia(rng, 3e-5),
                )
        self.weight_x = {link: u(0.05, 0.3) for _, link, *_ in self.arms}

    def urdf(self, edit=None) -> str:
        """The URDF text; edit(kind, name, value) may replace one part (see Invalid)."""
        e = edit or (lambda kind, name, value: value)
        out = ['<?xml version="1.0"?>', '<robot name="random_skater">', '<link name="world"/>']
        fj = e("free_type", "free_joint", self.free_type)
        limit = '<limit lower="-1e9" upper="1e9" effort="1" velocity="1"/>' if fj in ("revolute", "prismatic") else ""
        out.append(
            f'<joint name="{e("name", "free_joint", "free_joint")}" type="{fj}"><parent link="world"/>'
            f'<child link="middle_body"/><origin xyz="0 0 0.1" rpy="0 0 {f(self.rng.uniform(-1, 1))}"/>'
            f'<axis xyz="{e("axis", "free_joint", "0 0 1")}"/>{limit}'
            f'<dynamics damping="{f(e("damping", "free_joint", self.damping))}" '
            f'friction="{f(e("friction", "free_joint", self.friction))}"/></joint>'
        )

        def link(name):
            m, xyz, rpy, I = self.links[name]
            body = e("inertial", name, inertial(e("mass", name, m), e("com", name, xyz), rpy, e("inertia", name, I)))
            out.append(f'<link name="{name}">{body}</link>')

        link("middle_body")
        for name, xyz, rpy in self.motors:
            out.append(
                f'<joint name="{name}_mount" type="fixed"><parent link="middle_body"/><child link="{name}"/>'
                f'<origin xyz="{" ".join(f(v) for v in e("mount", name, xyz))}" rpy="{rpy_text(rpy)}"/></joint>'
            )
            link(name)
        for j, name, xyz, yaw, lo, hi, vel, eff in self.arms:
            lo, hi = e("limit", j, (lo, hi))
            vel, eff = e("velocity", j, (vel, eff))
            lim = e(
                "limit_element", j, f'<limit lower="{f(lo)}" upper="{f(hi)}" effort="{f(eff)}" velocity="{f(vel)}"/>'
            )
            out.append(
                f'<joint name="{e("name", j, j)}" type="{e("type", j, "revolute")}">'
                f'<parent link="{e("parent", j, "middle_body")}"/><child link="{name}"/>'
                f'<origin xyz="{" ".join(f(v) for v in e("pivot", j, xyz))}" '
                f'rpy="{rpy_text(e("rpy", j, (0.0, 0.0, yaw)))}"/>'
                f'<axis xyz="{e("axis", j, "0 0 1")}"/>{lim}<dynamics damping="0" friction="0"/></joint>'
            )
            link(name)
            if name + "_weight" in self.links:
                out.append(
                    f'<joint name="{name}_weight_mount" type="fixed"><parent link="{name}"/>'
                    f'<child link="{name}_weight"/><origin xyz="{f(self.weight_x[name])} 0 0.02" '
                    f'rpy="0 0 {f(self.rng.uniform(-3, 3))}"/></joint>'
                )
                link(name + "_weight")
        out.append("</robot>")
        return "\n".join(out)


def invalid_cases(rng):
    """(rule, edit) pairs: each validation rule of load_rig broken once on a fresh random rig."""
    two_pi = 2 * math.pi

    def on(kind0, names, value):
        names = (names,) if isinstance(names, str) else names

        def edit(kind, name, v):
            if kind == kind0 and name in names:
                return value(v) if callable(value) else value
            return v

        return edit

    return [
        ("missing free joint", on("name", "free_joint", "free_hinge")),
        ("missing arm joint", on("name", "arm2_joint", "arm2_hinge")),
        ("free joint fixed", on("free_type", "free_joint", "fixed")),
        ("free joint prismatic", on("free_type", "free_joint", "prismatic")),
        ("arm joint continuous", on("type", "arm1_joint", "continuous")),
        ("free joint axis", on("axis", "free_joint", "0 1 0")),
        ("arm joint axis", on("axis", "arm2_joint", "0 0 -1")),
        ("arm parent", on("parent", "arm1_joint", "world")),
        ("limit missing", on("limit_element", "arm2_joint", "")),
        ("limit lower <= 0", on("limit", "arm1_joint", lambda v: (-rng.uniform(0, 1), v[1]))),
        ("limit upper >= 2 pi", on("limit", "arm2_joint", lambda v: (v[0], two_pi + rng.uniform(0, 1)))),
        ("limit lower >= upper", on("limit", "arm1_joint", lambda v: (v[1], v[0]))),
        ("velocity <= 0", on("velocity", "arm1_joint", lambda v: (-v[0], v[1]))),
        ("effort <= 0", on("velocity", "arm2_joint", lambda v: (v[0], 0.0))),
        ("friction < 0", on("friction", "free_joint", lambda v: -rng.uniform(1e-5, 1e-3))),
        ("damping < 0", on("damping", "free_joint", lambda v: -rng.uniform(1e-6, 1e-4))),
        ("mass <= 0", on("mass", "arm1", lambda v: -v)),
        ("mass zero on a fixed child", on("mass", "arm2_weight", 0.0)),
        ("inertia not positive definite", on("inertia", "middle_body", lambda v: (v[0], 0.0, 0.0, v[3], 0.0, -v[5]))),
        ("inertia triangle", on("inertia", "arm2", lambda v: (1e-5, 0.0, 0.0, 1e-5, 0.0, 3e-5))),
        ("inertia not finite", on("inertia", "arm1", lambda v: (v[0], v[1], v[2], v[3], v[4], math.inf))),
        ("no inertial", on("inertial", ("arm2", "arm2_weight"), "")),
        ("arm origin tilted", on("rpy", "arm1_joint", lambda v: (rng.uniform(0.01, 0.5), 0.0, v[2]))),
        ("com off axis", on("com", "arm1", lambda v: (v[0], rng.choice([-1, 1]) * rng.uniform(1e-6, 0.05), v[2]))),
        ("pivot off axis", on("pivot", "arm2_joint", lambda v: (v[0], rng.uniform(1e-6, 0.05), v[2]))),
        ("fixed child off axis", on("mount", "motor1", lambda v: (v[0], rng.uniform(0.01, 0.05), v[2]))),
    ]


def python_side(path, shapes):
    """What the C++ printer prints, from skater_description.model: key -> list of floats, or
    {"error": message}."""
    try:
        rig = model.load_rig(path)
    except model.ModelError as e:
        return {"error": str(e)}
    out = {}
    for label, b in (("arm1", rig.arm1), ("middle", rig.middle), ("arm2", rig.arm2)):
        out[f"{label}.mass"] = [b.mass]
        out[f"{label}.com"] = [float(b.com[0]), float(b.com[1])]
        out[f"{label}.izz"] = [b.izz]
        out[f"{label}.pivot"] = [float(b.pivot[0]), float(b.pivot[1])]
    for j, lim in rig.limits.items():
        out[f"limit.{j}"] = [lim.lower, lim.upper, lim.velocity, lim.effort]
    out["free_joint"] = [rig.free_joint.friction, rig.free_joint.damping]
    for mode in model.MODES:
        k = model.inertia_coefficients(rig, mode)
        out[f"{mode}.k"] = [k.k11, k.k12, k.k13, k.k22, k.k23, k.k33]
        for i, (p1, p2) in enumerate(shapes):
            out[f"{mode}.M.{i}"] = list(k.mass_matrix(p1, p2).ravel())
            out[f"{mode}.a.{i}"] = [float(x) for x in k.a(p1, p2)]
            out[f"{mode}.b.{i}"] = [float(x) for x in k.b(p1, p2)]
    return out


def cpp_side(requests):
    """Runs the printer once on [(path, shapes)]; path -> key -> list of floats or {"error": msg}."""
    text = "".join(p + "".join(f" {f(a)} {f(b)}" for a, b in sh) + "\n" for p, sh in requests)
    res = subprocess.run([printer_path()], input=text, capture_output=True, text=True, timeout=600)
    if res.returncode != 0:
        raise RuntimeError(f"print_planar_model exit {res.returncode}: {res.stderr}")
    out, cur, err = {}, None, None
    for line in res.stdout.splitlines():
        if line.startswith("file "):
            cur = out.setdefault(line[5:], {})
        elif line == "end":
            if err is not None:
                cur["error"] = "\n".join(err)
            cur, err = None, None
        elif err is not None:
            err.append(line)  # a message of several lines
        elif line.startswith("error "):
            err = [line[6:]]
        else:
            key, *vals = line.split(" ")
            cur[key] = [float(v) for v in vals]
    return out


_COMPUTED = re.compile(r"\((eigenvalues|principal moments) \[([^\]]*)\]")


def same_message(a: str, b: str):
    """(a, b) with the computed eigenvalue lists that messages on inertia tensors carry replaced by
    one placeholder when they agree to REL of their largest magnitude (two eigensolvers, LAPACK's
    and Eigen's, may differ in the last ulp even on a diagonal tensor); otherwise unchanged, so
    that the assertion shows them. Every other character, parsed numbers included, must match."""
    ma, mb = _COMPUTED.search(a), _COMPUTED.search(b)
    if not (ma and mb and ma.group(1) == mb.group(1)):
        return a, b
    va = [float(x) for x in ma.group(2).split(",")]
    vb = [float(x) for x in mb.group(2).split(",")]
    scale = max(abs(x) for x in va + vb)
    if len(va) == len(vb) and all(abs(x - y) <= REL * scale for x, y in zip(va, vb)):
        return _COMPUTED.sub(r"(\1 [...]", a), _COMPUTED.sub(r"(\1 [...]", b)
    return a, b


class CrossLanguage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="skater_crosslang_")
        rng = np.random.default_rng(SEED)
        cls.valid, cls.invalid, requests = [], [], []
        for i in range(N_VALID):
            rr = RandomRig(rng)
            path = os.path.join(cls.dir, f"valid_{i:03d}.urdf")
            with open(path, "w") as fh:
                fh.write(rr.urdf())
            lims = [(a[4], a[5]) for a in rr.arms]
            shapes = [(rng.uniform(*lims[0]), rng.uniform(*lims[1])) for _ in range(N_SHAPES)]
            cls.valid.append((path, shapes))
            requests.append((path, shapes))
        for i, (rule, edit) in enumerate(invalid_cases(rng)):
            path = os.path.join(cls.dir, f"invalid_{i:02d}.urdf")
            with open(path, "w") as fh:
                fh.write(RandomRig(rng, full=True).urdf(edit))
            cls.invalid.append((rule, path))
            requests.append((path, []))
        cls.cpp = cpp_side(requests)

    @classmethod
    def tearDownClass(cls):
        __import__("shutil").rmtree(cls.dir, True)

    def test_valid_rigs_agree(self):
        worst = {}
        for path, shapes in self.valid:
            py, cc = python_side(path, shapes), self.cpp[path]
            self.assertNotIn("error", py, f"{path}: the generator made an invalid rig: {py.get('error')}")
            self.assertNotIn("error", cc, f"{path}: C++ refused a rig Python accepts: {cc.get('error')}")
            self.assertEqual(sorted(py), sorted(cc), path)
            for label in ("arm1", "middle", "arm2"):
                for key in ("mass", "izz"):
                    self._close(
                        path, f"{label}.{key}", py[f"{label}.{key}"], cc[f"{label}.{key}"], py[f"{label}.{key}"], worst
                    )
                for key in ("com", "pivot"):
                    v = py[f"{label}.{key}"]
                    self._close(path, f"{label}.{key}", v, cc[f"{label}.{key}"], [math.hypot(*v)] * 2, worst)
            for key in py:
                if key.split(".")[0] in ("limit", "free_joint"):  # numbers as parsed: no arithmetic
                    self.assertEqual(py[key], cc[key], f"{path} {key}")
            for mode in model.MODES:
                k = py[f"{mode}.k"]
                kd = dict(zip(("11", "12", "13", "22", "23", "33"), k))
                scale = [
                    kd["11"],
                    math.sqrt(kd["11"] * kd["22"]),
                    math.sqrt(kd["11"] * kd["33"]),
                    kd["22"],
                    math.sqrt(kd["22"] * kd["33"]),
                    kd["33"],
                ]
                self._close(path, f"{mode}.k", k, cc[f"{mode}.k"], scale, worst)
                for i in range(len(shapes)):
                    M = py[f"{mode}.M.{i}"]
                    mscale = [math.sqrt(abs(M[3 * (r // 3) + r // 3] * M[3 * (r % 3) + r % 3])) for r in range(9)]
                    self._close(path, f"{mode}.M.{i}", M, cc[f"{mode}.M.{i}"], mscale, worst)
                    # a_i: column sums of M; b = -a1/S, -a3/S with S the total inertia
                    a = py[f"{mode}.a.{i}"]
                    ascale = [sum(abs(M[3 * r + c]) for r in range(3)) for c in range(3)]
                    self._close(path, f"{mode}.a.{i}", a, cc[f"{mode}.a.{i}"], ascale, worst)
                    # b1 = -a1 / S: relative errors of a1 and S add
                    S = sum(a)
                    bscale = [ascale[j] / S + abs(a[j]) * sum(ascale) / S**2 for j in (0, 2)]
                    self._close(path, f"{mode}.b.{i}", py[f"{mode}.b.{i}"], cc[f"{mode}.b.{i}"], bscale, worst)
        print("worst |C++ - Python| / scale, in eps:", {k: round(v / EPS, 1) for k, v in sorted(worst.items())})

    def _close(self, path, key, a, b, scale, worst):
        self.assertEqual(len(a), len(b), f"{path} {key}")
        kind = ".".join(key.split(".")[:2])
        for x, y, s in zip(a, b, scale):
            rel = abs(x - y) / s if s > 0 else abs(x - y)
            worst[kind] = max(worst.get(kind, 0.0), rel)
            self.assertLessEqual(rel, REL, f"{path} {key}: Python {x!r}, C++ {y!r} (scale {s:.3g})")

    def test_each_rule_gives_the_same_message(self):
        self.assertGreaterEqual(len(self.invalid), 20)
        for rule, path in self.invalid:
            with self.subTest(rule=rule):
                py, cc = python_side(path, []), self.cpp[path]
                self.assertIn("error", py, f"{rule}: Python accepted the broken URDF {path}")
                self.assertIn("error", cc, f"{rule}: C++ accepted the broken URDF {path}")
                if rule in KNOWN_DIVERGENCES:
                    self.assertNotEqual(
                        cc["error"], py["error"], f"{rule}: the C++ twin agrees now: remove it from KNOWN_DIVERGENCES"
                    )
                else:
                    self.assertEqual(*same_message(cc["error"], py["error"]), f"{rule} ({path})")
        self.assertLessEqual(set(KNOWN_DIVERGENCES), {r for r, _ in self.invalid})

    def test_generator_covers_the_model(self):
        # the random rigs exercise what they claim: both joint types, rotated arm frames, fixed
        # children on every body, zero friction, and k13 != 0 (free) vs == 0 (pinned)
        text = "".join(open(p).read() for p, _ in self.valid)
        for s in (
            'type="continuous"',
            'type="revolute"',
            'rpy="0.0 0.0 3.14159',
            "_weight_mount",
            "motor1_mount",
            'friction="0.0"',
        ):
            self.assertIn(s, text)
        ks = [python_side(p, [])["free.k"][2] for p, _ in self.valid[:20]]
        self.assertTrue(all(k != 0.0 for k in ks))


if __name__ == "__main__":
    unittest.main()
