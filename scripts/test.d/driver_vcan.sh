#!/usr/bin/env bash
# skater_driver: the driver core against the simulator's box over a real SocketCAN vcan0
# (skater_driver_test_vcan_sim: move/hold, e-stop, reset in lockstep). Where this kernel has vcan
# (or can create vcan0) it runs directly; where it lacks CAN it runs inside
# ../shared/tools/in-vcan-vm (called from the repo root); otherwise it is skipped with the reason
# printed and recorded. $1 = results dir; writes $1/skater_driver/vcan_sim.xml.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ws=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
results=$1
bin=$ws/devel/lib/skater_driver/skater_driver_test_vcan_sim
xml=$results/skater_driver/vcan_sim.xml
mkdir -p "$results/skater_driver"
[ -x "$bin" ] || { echo "driver_vcan: $bin not built" >&2; exit 1; }

skip() {
  echo "driver_vcan: SKIPPED: $1"
  cat > "$xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="skater_driver_vcan_sim" tests="1" failures="0" errors="0" skipped="1">
  <testcase classname="skater_driver.vcan_sim" name="vcan_suite"><skipped message="$1"/></testcase>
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
  echo "driver_vcan: kernel has vcan: running directly on vcan0"
  ip link set up vcan0 2>/dev/null || true
  rc=0
  "$bin" --gtest_output="xml:$xml" || rc=$?
  [ $created = 0 ] || ip link del vcan0 2>/dev/null || true
  exit $rc
fi

echo "driver_vcan: this kernel has no vcan: running inside ../shared/tools/in-vcan-vm"
vmout=build/skater_driver_vm
rm -rf "${ws:?}/$vmout"; mkdir -p "$ws/$vmout"
cd "$ws"
rc=0
VCANVM_TIMEOUT=${VCANVM_TIMEOUT:-300} "$vcanvm" bash -c "
  cd $vmout && $bin --gtest_output=xml:vcan_sim.xml" || rc=$?
if [ -f "$ws/$vmout/vcan_sim.xml" ]; then
  cp "$ws/$vmout/vcan_sim.xml" "$xml"
else
  echo "driver_vcan: no XML from the VM run (rc=$rc)" >&2
  [ $rc != 0 ] || rc=1
fi
exit $rc
