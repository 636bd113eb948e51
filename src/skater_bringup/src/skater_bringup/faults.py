"""Names of skater_driver's latched fault bits (ControllerState.faults, a uint32).

The same table as skater_driver's faultName()/faultNames() (src/faults.cpp, bits in
include/skater_driver/faults.h); test/test_faults_table.py parses those two C++ files and fails
if this table drifts from them.
"""

from __future__ import annotations

from typing import Dict

#: bit index -> name, as skater_driver's faultName()
FAULT_NAMES: Dict[int, str] = {
    0: "missing_frames",
    1: "sequence_mismatch",
    2: "pot_out_of_range",
    3: "tracking_error",
    4: "commanded_angle_limit",
    5: "measured_angle_limit",
    6: "box_fault",
    7: "bus_off",
    8: "estop",
    9: "heartbeat_lost",
    10: "protocol_version",
    11: "box_reset",
    12: "foreign_commander",
    13: "sensor_jump",
    14: "sensor_stuck",
}


def fault_names(bits: int) -> str:
    """The names of the set bits of `bits`, comma-separated, "none" for 0, "bitN" for a bit
    without a name (as skater_driver's faultNames())."""
    if bits < 0 or bits >= 1 << 32:
        raise ValueError(f"fault bits {bits} are not a uint32")
    if bits == 0:
        return "none"
    return ",".join(FAULT_NAMES.get(i, f"bit{i}") for i in range(32) if bits & (1 << i))
