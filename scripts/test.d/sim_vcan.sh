#!/usr/bin/env bash
# skater_sim: the simulated interface box on a real SocketCAN vcan0 (skater_sim_test_box_vcan:
# lockstep exchange through the kernel, real-time watchdog). Runs directly where the kernel
# has vcan (or can create vcan0), inside ../shared/tools/in-vcan-vm (called from the repo
# root) where it lacks CAN, and is otherwise skipped with the reason printed and recorded.
# $1 = results dir; writes $1/skater_sim/box_vcan.xml.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ws=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
results=$1
bin=$ws/devel/lib/skater_sim/skater_sim_test_box_vcan
xml=$results/skater_sim/box_vcan.xml
mkdir -p "$results/skater_sim"
[ -x "$bin" ] || { echo "sim_vcan: $bin not built" >&2; exit 1; }

skip() {
  echo "sim_vcan: SKIPPED: $1"
  cat > "$xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="skater_sim_box_vcan" tests="1" failures="0" errors="0" skipped="1">
  <testcase classname="skater_sim.box_vcan" name="vcan_suite"><skipped message="$1"/></testcase>
</testsuite>
XML
  exit 0
}

vcanvm=${SKATER_CAN_VCANVM:-../shared/tools/in-vcan-vm}
created=0
if ip -d link show vcan0 2>/dev/null | grep -q vcan; then
  mode=direct
elif [ "$(id -u)" = 0 ] && { modprobe vcan 2>/dev/null || true; ip link add dev vcan0 type vcan 2>/dev/null; }; then
  ip link set up vcan0; created=1; mode=direct
elif (cd "$ws" && [ -x "$vcanvm" ]); then
  mode=vm
else
  skip "this kernel has no vcan and $vcanvm (from the repo root) is absent"
fi

if [ $mode = direct ]; then
  echo "sim_vcan: kernel has vcan: running directly on vcan0"
  ip link set up vcan0 2>/dev/null || true
  rc=0
  "$bin" --gtest_output="xml:$xml" || rc=$?
  [ $created = 0 ] || ip link del vcan0 2>/dev/null || true
  exit $rc
fi

echo "sim_vcan: this kernel has no vcan: running inside ../shared/tools/in-vcan-vm"
vmout=build/skater_sim_vm
rm -rf "${ws:?}/$vmout"; mkdir -p "$ws/$vmout"
cd "$ws"
rc=0
VCANVM_TIMEOUT=${VCANVM_TIMEOUT:-240} "$vcanvm" bash -c "
  cd $vmout && $bin --gtest_output=xml:box_vcan.xml" || rc=$?
if [ -f "$ws/$vmout/box_vcan.xml" ]; then
  cp "$ws/$vmout/box_vcan.xml" "$xml"
else
  echo "sim_vcan: no XML from the VM run (rc=$rc)" >&2
  [ $rc != 0 ] || rc=1
fi
exit $rc
