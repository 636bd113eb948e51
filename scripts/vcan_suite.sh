#!/usr/bin/env bash
# Runs one compiled gtest suite over a real SocketCAN vcan0: directly where this kernel has vcan
# (or can create vcan0), inside ../shared/tools/in-vcan-vm (a throwaway qemu VM with vcan0,
# called from the repo root) where it lacks CAN, and otherwise records a skipped test with the
# reason printed. Used by scripts/test.d/*_vcan.sh.
#
# usage: vcan_suite.sh TAG PACKAGE BINARY XMLNAME RESULTS_DIR [VM_TIMEOUT_S]
#   writes RESULTS_DIR/PACKAGE/XMLNAME.xml; BINARY is devel/lib/PACKAGE/BINARY.
# SKATER_CAN_VCANVM overrides the VM tool's path for a manual run from a checkout that does
# not sit beside shared/ (e.g. a git worktree); CI clones the repo beside shared/.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
tag=$1 pkg=$2 name=$3 xmlname=$4 results=$5 vm_timeout=${6:-300}
ws=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=$ws/devel/lib/$pkg/$name
xml=$results/$pkg/$xmlname.xml
mkdir -p "$results/$pkg"
[ -x "$bin" ] || { echo "$tag: $bin not built" >&2; exit 1; }

skip() {
  echo "$tag: SKIPPED: $1"
  cat > "$xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="${pkg}_${xmlname}" tests="1" failures="0" errors="0" skipped="1">
  <testcase classname="$pkg.$xmlname" name="vcan_suite"><skipped message="$1"/></testcase>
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
  echo "$tag: kernel has vcan: running $name directly on vcan0"
  ip link set up vcan0 2>/dev/null || true
  rc=0
  "$bin" --gtest_output="xml:$xml" || rc=$?
  [ $created = 0 ] || ip link del vcan0 2>/dev/null || true
  exit $rc
fi

# The VM shares only the current directory read-write: run from the repo root and write the
# XML under build/ (inside it), then copy it to the results dir.
echo "$tag: this kernel has no vcan: running $name inside $vcanvm"
vmout=build/${pkg}_${xmlname}_vm
rm -rf "${ws:?}/$vmout"; mkdir -p "$ws/$vmout"
cd "$ws"
rc=0
VCANVM_TIMEOUT=${VCANVM_TIMEOUT:-$vm_timeout} "$vcanvm" bash -c "
  cd $vmout && uname -r && $bin --gtest_output=xml:$xmlname.xml" || rc=$?
if [ $rc = 125 ] || [ $rc = 124 ]; then
  echo "$tag: the VM itself failed (rc=$rc)" >&2
fi
if [ -f "$ws/$vmout/$xmlname.xml" ]; then
  cp "$ws/$vmout/$xmlname.xml" "$xml"
else
  echo "$tag: no XML from the VM run (rc=$rc)" >&2
  [ $rc != 0 ] || rc=1
fi
exit $rc
