"""Make skater_planner importable when a test runs from the source tree without a catkin build."""
import os
import sys

_SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
try:
    import skater_planner.spatial  # noqa: F401
except ImportError:
    sys.path.insert(0, _SRC)
