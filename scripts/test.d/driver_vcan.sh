#!/usr/bin/env bash
# skater_driver: the driver core against the simulator's box on SocketCAN (move/hold, e-stop, reset in lockstep).
# Over a real vcan0: directly, in ../shared/tools/in-vcan-vm, or skipped with the reason
# (scripts/vcan_suite.sh). $1 = results dir; writes $1/skater_driver/vcan_sim.xml.
exec "$(dirname "${BASH_SOURCE[0]}")/../vcan_suite.sh" driver_vcan skater_driver skater_driver_test_vcan_sim vcan_sim "$1" 300
