#!/usr/bin/env bash
# skater_can: builds the libFuzzer target on the decoder with clang (ASan+UBSan) and runs it
# for a bounded time (SKATER_CAN_FUZZ_SECONDS, default 30). Any crash, sanitizer report or
# property violation fails. $1 = results dir; writes $1/skater_can/fuzz.xml.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ws=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
results=$1
secs=${SKATER_CAN_FUZZ_SECONDS:-30}
pkg=$ws/src/skater_can
out=$ws/build/skater_can_fuzz
mkdir -p "$out/corpus" "$results/skater_can"
xml=$results/skater_can/fuzz.xml
report() {  # $1 = failure message or empty
  local body=""
  [ -z "$1" ] || body="<failure message=\"$1\"><![CDATA[$(tail -n 40 "$out/fuzz.log" 2>/dev/null | sed 's/]]>/]] >/g')]]></failure>"
  cat > "$xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="skater_can_fuzz" tests="1" failures="$([ -z "$1" ] && echo 0 || echo 1)" errors="0" skipped="0">
  <testcase classname="skater_can.fuzz" name="decoder_${secs}s">$body</testcase>
</testsuite>
XML
}
if ! command -v clang++ >/dev/null; then
  echo "can_fuzz: clang++ missing (scripts/deps.sh installs clang)"; report "clang++ not installed"; exit 1
fi
srcs=(box_protocol.cpp codec.cpp frame.cpp signals.cpp candump_log.cpp)
if ! clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I"$pkg/include" "${srcs[@]/#/$pkg/src/}" "$pkg/tools/fuzz_decoder.cpp" \
    -o "$out/fuzz_decoder" > "$out/fuzz.log" 2>&1; then
  cat "$out/fuzz.log"; report "fuzz target failed to build"; exit 1
fi
# Seed corpus: the protocol's frames (id LE, dlc, payload), so the fuzzer starts inside.
printf '\x00\x01\x00\x00\x05\x01\x01\xd8\x0c\x01' > "$out/corpus/seed_command"
printf '\x80\x01\x00\x00\x07\x01\xff\x0f\x00\x02\x03\x00' > "$out/corpus/seed_sensor"
printf '\x00\x07\x00\x00\x08\x01\x00\x00\x00\x14\x01\x00\x00' > "$out/corpus/seed_heartbeat"
printf '(1436509052.249713) can0 180#01FF0F00020300' > "$out/corpus/seed_log"
echo "can_fuzz: running fuzz_decoder for ${secs}s"
if ASAN_OPTIONS=detect_leaks=1 "$out/fuzz_decoder" -max_total_time="$secs" -max_len=64 \
    -print_final_stats=1 -artifact_prefix="$out/" "$out/corpus" > "$out/fuzz.log" 2>&1; then
  grep -E '^stat::number_of_executed_units|^#[0-9]+.*DONE' "$out/fuzz.log" | tail -n 2
  report ""
else
  tail -n 40 "$out/fuzz.log"; report "fuzzer found a crash (artifact in build/skater_can_fuzz)"; exit 1
fi
