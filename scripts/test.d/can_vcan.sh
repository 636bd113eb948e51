#!/usr/bin/env bash
# skater_can: the SocketCAN gtest suite (frames both ways, filters, timestamps, error frames, down/up, can-utils cansend/candump/canplayer interop).
# Over a real vcan0: directly, in ../shared/tools/in-vcan-vm, or skipped with the reason
# (scripts/vcan_suite.sh). $1 = results dir; writes $1/skater_can/socketcan.xml.
exec "$(dirname "${BASH_SOURCE[0]}")/../vcan_suite.sh" can_vcan skater_can skater_can_test_socketcan socketcan "$1" 240
