#!/usr/bin/env bash
# skater_sim: the simulated interface box on SocketCAN (lockstep exchange through the kernel, real-time watchdog).
# Over a real vcan0: directly, in ../shared/tools/in-vcan-vm, or skipped with the reason
# (scripts/vcan_suite.sh). $1 = results dir; writes $1/skater_sim/box_vcan.xml.
exec "$(dirname "${BASH_SOURCE[0]}")/../vcan_suite.sh" sim_vcan skater_sim skater_sim_test_box_vcan box_vcan "$1" 240
