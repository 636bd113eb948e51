#!/usr/bin/env bash
# skater_can: the SocketCAN gtest suite (skater_can_test_socketcan) over a real vcan0, with
# can-utils cansend/candump interop inside it. Where this kernel has vcan (or can create
# vcan0) it runs directly; where it lacks CAN it runs inside ../shared/tools/in-vcan-vm
# (a throwaway qemu VM with vcan0, called from the repo root); otherwise it is skipped with
# the reason printed and recorded. $1 = results dir; writes $1/skater_can/socketcan.xml.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ws=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
results=$1
bin=$ws/devel/lib/skater_can/skater_can_test_socketcan
xml=$results/skater_can/socketcan.xml
mkdir -p "$results/skater_can"
[ -x "$bin" ] || { echo "can_vcan: $bin not built" >&2; exit 1; }

skip() {
  echo "can_vcan: SKIPPED: $1"
  cat > "$xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="skater_can_socketcan" tests="1" failures="0" errors="0" skipped="1">
  <testcase classname="skater_can.socketcan" name="vcan_suite"><skipped message="$1"/></testcase>
</testsuite>
XML
  exit 0
}

# The VM tool lives next to the repo (CI clones the repo beside shared/). SKATER_CAN_VCANVM
# overrides the path for a manual run from a checkout elsewhere (e.g. a git worktree).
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
  echo "can_vcan: kernel has vcan: running the suite directly on vcan0"
  ip link set up vcan0 2>/dev/null || true
  rc=0
  "$bin" --gtest_output="xml:$xml" || rc=$?
  [ $created = 0 ] || ip link del vcan0 2>/dev/null || true
  exit $rc
fi

# The VM shares only the current directory read-write: run from the repo root and write
# the XML under build/ (inside it), then copy it to the results dir.
echo "can_vcan: this kernel has no vcan: running the suite inside $vcanvm"
vmout=build/skater_can_vm
rm -rf "$ws/$vmout"; mkdir -p "$ws/$vmout"
cd "$ws"
rc=0
VCANVM_TIMEOUT=${VCANVM_TIMEOUT:-240} "$vcanvm" bash -c "
  cd $vmout && uname -r && $bin --gtest_output=xml:socketcan.xml" || rc=$?
if [ $rc = 125 ] || [ $rc = 124 ]; then
  echo "can_vcan: the VM itself failed (rc=$rc)" >&2
fi
if [ -f "$ws/$vmout/socketcan.xml" ]; then
  cp "$ws/$vmout/socketcan.xml" "$xml"
else
  echo "can_vcan: no XML from the VM run (rc=$rc)" >&2
  [ $rc != 0 ] || rc=1
fi
exit $rc
