#!/usr/bin/env bash
# Runs skater_can_bench on the host (loopback, UDP) and, where the kernel lacks CAN, again in
# the vcan VM (loopback, UDP, vcan0), labelling each. Figures are printed, never asserted.
# Usage (from the repo root, after a build): bash src/skater_can/scripts/bench.sh [ROUND_TRIPS]
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ws=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
n=${1:-20000}
bench=$ws/devel/lib/skater_can/skater_can_bench
vcanvm=${SKATER_CAN_VCANVM:-../shared/tools/in-vcan-vm}
cd "$ws"
echo "== host ($(uname -r))"
"$bench" --round-trips "$n"
if (cd "$ws" && [ -x "$vcanvm" ]) && ! ip -d link show vcan0 2>/dev/null | grep -q vcan; then
  echo "== qemu VM via $vcanvm (software emulation, CPU 15-20x slower)"
  "$vcanvm" "$bench" --round-trips "$((n / 4))" --codec-frames 200000 loopback udp vcan0
fi
