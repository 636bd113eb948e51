#!/usr/bin/env python3
"""skater_bringup.faults against skater_driver's C++ source, so the two tables cannot drift.

Parses the bit constants of skater_driver's include/skater_driver/faults.h (`kName = 1U << n`)
and the names of src/faults.cpp's faultName() (`case fault::kName: return "name";`), and checks
that the Python table has exactly the same bit -> name pairs; and that live_view shows names.
"""

import importlib.machinery
import importlib.util
import os
import re
import types
import unittest

import rospkg

from skater_bringup.faults import FAULT_NAMES, fault_names


def cpp_fault_table(driver_dir):
    """{bit index: name} from skater_driver's faults.h and faults.cpp."""
    h = open(os.path.join(driver_dir, "include", "skater_driver", "faults.h")).read()
    cpp = open(os.path.join(driver_dir, "src", "faults.cpp")).read()
    # faultName()'s body only (faultMeaning() has the same cases, returning the explanations)
    m = re.search(r"const char\* faultName\(uint32_t bit\)\n\{\n(.*?)\n\}\n", cpp, re.S)
    if not m:
        raise AssertionError("faults.cpp: no 'const char* faultName(uint32_t bit)' definition")
    cpp = m.group(1)
    bits = {
        m.group(1): int(m.group(2)) for m in re.finditer(r"constexpr\s+uint32_t\s+(k\w+)\s*=\s*1U\s*<<\s*(\d+)\s*;", h)
    }
    names = dict(re.findall(r'case\s+fault::(k\w+)\s*:\s*return\s+"([^"]*)"\s*;', cpp))
    if not bits or not names:
        raise AssertionError(
            f"parsed {len(bits)} bits from faults.h and {len(names)} names from faults.cpp: "
            "the C++ layout changed, update this parser"
        )
    unknown = set(names) - set(bits)
    if unknown:
        raise AssertionError(f"faults.cpp names constants that faults.h does not define: {sorted(unknown)}")
    return {bits[k]: n for k, n in names.items()}, bits


class TestFaultTable(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.driver = rospkg.RosPack().get_path("skater_driver")
        cls.cpp, cls.bits = cpp_fault_table(cls.driver)

    def test_same_table_as_the_driver(self):
        for bit, name in sorted(self.cpp.items()):
            self.assertEqual(
                FAULT_NAMES.get(bit),
                name,
                f"bit {bit}: faults.cpp says '{name}', skater_bringup.faults says '{FAULT_NAMES.get(bit)}'",
            )
        extra = set(FAULT_NAMES) - set(self.cpp)
        self.assertFalse(extra, f"skater_bringup.faults names bits {sorted(extra)} that faults.cpp does not")

    def test_every_driver_bit_has_a_name(self):
        # kCount is the number of bits; every bit below it is named in faults.cpp
        text = open(os.path.join(self.driver, "include", "skater_driver", "faults.h")).read()
        m = re.search(r"kCount\s*=\s*(\d+)", text)
        self.assertIsNotNone(m, "faults.h has no kCount")
        self.assertEqual(sorted(self.cpp), list(range(int(m.group(1)))))

    def test_fault_names(self):
        self.assertEqual(fault_names(0), "none")
        self.assertEqual(fault_names(1 | 1 << 6), "missing_frames,box_fault")
        self.assertEqual(fault_names(1 << 31), "bit31")
        with self.assertRaises(ValueError):
            fault_names(1 << 32)

    def test_live_view_shows_names(self):
        path = os.path.join(rospkg.RosPack().get_path("skater_bringup"), "nodes", "live_view")
        loader = importlib.machinery.SourceFileLoader("live_view_under_test", path)
        mod = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
        loader.exec_module(mod)
        cs = types.SimpleNamespace(
            loop_time=1.0,
            mode=1,
            faults=(1 << 6) | (1 << 9),
            q_desired=[0.0, 0.0],
            q=[0.0, 0.0],
            error=[0.0, 0.0],
            psi3=0.0,
        )
        first = mod.render(cs, None, None, "")[0]
        self.assertIn("box_fault,heartbeat_lost", first)
        self.assertNotIn("0x", first)


if __name__ == "__main__":
    unittest.main()
