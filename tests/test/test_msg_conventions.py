#!/usr/bin/env python3
"""What skater_msgs adds over ROS serialisation, checked where the project's code relies on it
(replaces round trips that only tested genpy/roscpp; no master needed):

* ControllerState.MODE_* are skater_driver's `enum class Mode` values: the driver node publishes
  `static_cast<uint8_t>(mode)`; SimGroundTruth.box_state documents skater_can's BoxState values,
  which the sim node casts the same way.
* ControllerState begins with the header and then `uint64 cycle`: skater_bringup.analysis reads
  the cycle from the raw bytes there (_raw_cycle) without deserialising the message.
* InertiaCoefficients carries skater_description's k_ij under the same names and modes:
  skater_planner.ros_msgs fills it with **KCoefficients.as_dict() and mode = the plan's model.
* JointScript.METHOD_* name every method a planner's plan can carry.
"""

import io
import math
import os
import re
import unittest

import rospkg

from skater_bringup import analysis
from skater_description import model
from skater_msgs.msg import ControllerState, InertiaCoefficients, JointScript, SimGroundTruth
from skater_planner import planner as planner_mod
from skater_planner.models import default_urdf
from skater_planner.ros_msgs import plan_to_msg
from skater_planner.systems import SkaterSystem


def constants(cls, prefix):
    """{NAME_WITHOUT_PREFIX: value} of a message class's constants."""
    return {n[len(prefix) :]: getattr(cls, n) for n in dir(cls) if n.startswith(prefix) and n.isupper()}


def cpp_enum(header: str, name: str):
    """{kName: value} of `enum class name : type { kA = 0, ... }` in a C++ header (source text)."""
    text = open(header).read()
    m = re.search(r"enum\s+class\s+" + name + r"\b[^{]*\{(.*?)\};", text, re.S)
    if m is None:
        raise AssertionError(f"{header} has no enum class {name}")
    body = re.sub(r"//[^\n]*", "", m.group(1))
    return {k: int(v) for k, v in re.findall(r"(k\w+)\s*=\s*(\d+)", body)}


def camel_to_upper(k: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", k[1:]).upper()


class Enums(unittest.TestCase):
    def test_controller_modes_are_the_drivers(self):
        rp = rospkg.RosPack()
        mode = cpp_enum(os.path.join(rp.get_path("skater_driver"), "include", "skater_driver", "controller.h"), "Mode")
        self.assertEqual({camel_to_upper(k): v for k, v in mode.items()}, constants(ControllerState, "MODE_"))

    def test_box_state_documentation_is_skater_cans(self):
        rp = rospkg.RosPack()
        box = cpp_enum(os.path.join(rp.get_path("skater_can"), "include", "skater_can", "protocol.h"), "BoxState")
        with open(os.path.join(rp.get_path("skater_msgs"), "msg", "SimGroundTruth.msg")) as f:
            line = next(x for x in f if x.startswith("uint8 box_state"))
        documented = {name.lower(): int(v) for v, name in re.findall(r"(\d+) (\w+)", line.split("BoxState:")[1])}
        self.assertEqual({k[1:].lower(): v for k, v in box.items()}, documented)
        self.assertIn("box_state", SimGroundTruth.__slots__)


class RawLayout(unittest.TestCase):
    def test_raw_cycle_reads_the_serialised_cycle(self):
        # frame ids of any length, cycles beyond 32 bits
        for frame_id, cycle in (("", 0), ("x", 1), ("rig", 2**40 + 7), ("a" * 300, 2**64 - 1)):
            m = ControllerState(cycle=cycle)
            m.header.frame_id = frame_id
            m.header.seq = 123456
            m.psi3 = 1.25
            b = io.BytesIO()
            m.serialize(b)
            self.assertEqual(analysis._raw_cycle(b.getvalue()), cycle, frame_id)
        self.assertEqual(ControllerState._slot_types[:2], ["std_msgs/Header", "uint64"])


class Planner(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rig = model.load_rig(default_urdf())

    def planner(self, mode):
        k = model.inertia_coefficients(self.rig, mode)
        sysm = SkaterSystem(k, mode)
        cfg = planner_mod.PlannerConfig.from_rig(self.rig, max_velocity=5.0, max_acceleration=60.0)
        return planner_mod.Planner(sysm, cfg, mode), sysm, k

    def test_inertia_coefficients_carry_the_model(self):
        self.assertEqual(set(constants(InertiaCoefficients, "MODE_").values()), set(model.MODES))
        fields = [f for f, t in zip(InertiaCoefficients.__slots__, InertiaCoefficients._slot_types) if t == "float64"]
        self.assertEqual(sorted(fields), sorted(model.inertia_coefficients(self.rig, "free").as_dict()))
        for mode in model.MODES:
            pl, sysm, k = self.planner(mode)
            msg = plan_to_msg(pl.plan_move([2.0, 4.2, 0.0], [3.0, 3.0]), sysm)
            self.assertEqual(msg.k.mode, mode)
            self.assertEqual(msg.model, mode)
            for name, v in k.as_dict().items():
                self.assertEqual(getattr(msg.k, name), v, f"{mode} {name}")
            # pinned has no k13 (doc/model.md): the two situations are told apart in the message
            self.assertEqual(msg.k.k13 == 0.0, mode == "pinned")

    def test_every_plan_method_is_a_script_method(self):
        methods = set(constants(JointScript, "METHOD_").values())
        pl, sysm, _ = self.planner("pinned")
        start = [2.0, 4.2, 0.0]
        plans = [pl.plan_reorient(start, 0.8, method=m) for m in planner_mod.METHODS]
        plans += [pl.plan_move(start, [3.0, 3.0]), pl.plan_loops(start, 2, 0.1), pl.plan_correction(start, 0.4)]
        got = set()
        for p in plans:
            msg = plan_to_msg(p, sysm)
            self.assertIn(msg.method, methods)
            self.assertTrue(math.isfinite(msg.predicted_final_psi3))
            got.add(msg.method)
        self.assertEqual(got, methods, "a METHOD_* constant that no plan carries, or the other way round")


if __name__ == "__main__":
    unittest.main()
