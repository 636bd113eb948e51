"""The planner's margin has one home, the driver's script/position_margin (driver_limits)."""

import os
import tempfile
import unittest

import yaml

from skater_planner.driver_limits import check_margin, driver_yaml_path, script_margin
from skater_planner.planner import PlannerConfig


class DriverMargin(unittest.TestCase):
    def test_the_planner_defaults_to_the_drivers_shipped_margin(self):
        with open(driver_yaml_path()) as f:
            shipped = yaml.safe_load(f)["script"]["position_margin"]
        self.assertEqual(script_margin(), shipped)
        self.assertEqual(PlannerConfig(lower=(1.0, 1.0), upper=(5.0, 5.0)).margin, shipped)

    def test_a_smaller_planner_margin_is_refused_naming_both(self):
        check_margin(0.05, 0.05, "x")
        check_margin(0.08, 0.05, "x")
        with self.assertRaisesRegex(
            ValueError,
            r"planner margin 0.04 rad is below the driver's "
            r"script/position_margin 0.05 rad \(parameter /d\)",
        ):
            check_margin(0.04, 0.05, "parameter /d")

    def test_a_driver_config_without_the_margin_names_the_file(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "driver.yaml")
            with open(p, "w") as f:
                f.write("script: {max_velocity: 6.0}\n")
            with self.assertRaisesRegex(ValueError, "driver.yaml.*script/position_margin"):
                script_margin(p)
            with open(p, "w") as f:
                f.write("script: {position_margin: -1}\n")
            with self.assertRaisesRegex(ValueError, "= -1 is not a margin"):
                script_margin(p)


if __name__ == "__main__":
    unittest.main()
