#!/usr/bin/env python3
"""Cross-checks the C++ codec against cantools reading dbc/skater_box.dbc, both ways.

Run with the pinned cantools venv (scripts/test.d/can_cantools.sh creates it):
  cantools_crosscheck.py --dbc DBC --golden-tool skater_can_golden --golden FILE --junit XML
Checks:
  * the DBC loads; cycle times, protocol version and worst-case stuffed bus load <= 60 %;
  * C++ -> cantools: every vector `skater_can_golden emit` prints decodes in cantools to the
    same raw signals (and physical = raw * scale + offset), and cantools re-encodes the bytes;
  * cantools -> C++: vectors encoded by cantools from physical values (every signal at its DBC
    min, max and interior values) decode/re-encode identically in C++ (`skater_can_golden check`);
  * the committed golden file (used by the catkin gtest) equals the fresh cantools output;
  * a candump log written by the C++ CandumpWriter is parsed by cantools' log reader and
    decodes to the same frames.
"""

import argparse
import io
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest
from typing import Dict, List, Tuple
from xml.sax.saxutils import escape, quoteattr

import cantools
import cantools.logreader

ARGS = argparse.Namespace()
BUS_BITRATE = 1_000_000
MAX_LOAD = 0.60


def stuffed_bits(dlc: int) -> int:
    """Worst-case length of a standard-ID data frame incl. 3-bit intermission (Davis et al. 2007)."""
    return 8 * dlc + 47 + (34 + 8 * dlc - 1) // 4


def raw_range(sig) -> Tuple[int, int]:
    lo = round((sig.minimum - sig.offset) / sig.scale)
    hi = round((sig.maximum - sig.offset) / sig.scale)
    return lo, hi


def cantools_vectors(db) -> List[str]:
    """Vectors encoded by cantools from physical values: each signal at min, max, interior."""
    lines = []
    for msg in sorted(db.messages, key=lambda m: m.frame_id):
        sigs = msg.signals
        for i, sig in enumerate(sigs):
            lo, hi = raw_range(sig)
            span = hi - lo
            values = [lo, hi, lo + span // 3, lo + (2 * span) // 3, lo + span // 2]
            if lo < 0:
                values.append(0)
            for v in values:
                phys = {}
                for j, other in enumerate(sigs):
                    olo, ohi = raw_range(other)
                    if j == i:
                        raw = v
                    elif ohi - olo == 1:  # flags: alternate so set bits appear next to others
                        raw = olo + (i + j + v) % 2
                    else:
                        raw = olo + ((ohi - olo) * (j + 2)) // (len(sigs) + 2)
                    phys[other.name] = raw * other.scale + other.offset
                data = msg.encode(phys, strict=True)
                raw_sigs = msg.decode(data, decode_choices=False, scaling=False)
                kv = " ".join(f"{k}={int(raw_sigs[k])}" for k in sorted(raw_sigs))
                lines.append(f"{msg.name} {data.hex().upper()} {kv}")
    return lines


class CrossCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        cls.db = cantools.database.load_file(ARGS.dbc)

    def test_dbc_timing_version_and_bus_load(self) -> None:
        db = self.db
        self.assertEqual(db.dbc.attributes["ProtocolVersion"].value, 2)
        cyc = {m.name: m.cycle_time for m in db.messages}
        self.assertAlmostEqual(cyc["Command"], 0.4)
        self.assertAlmostEqual(cyc["Sensor"], 0.4)
        self.assertAlmostEqual(cyc["Heartbeat"], 100)
        load = 0.0
        for m in db.messages:
            period_ms = m.cycle_time or m.dbc.attributes["GenMsgDelayTime"].value  # event: inhibit
            self.assertGreater(period_ms, 0, m.name)
            load += stuffed_bits(m.length) * 1000.0 / period_ms
        print(
            f"worst-case stuffed bus load from the DBC: {load:.0f} bit/s = {100 * load / BUS_BITRATE:.2f} % of 1 Mbit/s"
        )
        self.assertLessEqual(load, MAX_LOAD * BUS_BITRATE)

    def test_cpp_encoded_vectors_decode_in_cantools(self) -> None:
        out = subprocess.run([ARGS.golden_tool, "emit"], check=True, capture_output=True, text=True).stdout
        lines = [l for l in out.splitlines() if l.strip()]
        self.assertGreater(len(lines), 100)
        for line in lines:
            name, hexdata, *kvs = line.split()
            want = {k: int(v) for k, v in (kv.split("=") for kv in kvs)}
            msg = self.db.get_message_by_name(name)
            data = bytes.fromhex(hexdata)
            self.assertEqual(len(data), msg.length, line)
            got = msg.decode(data, decode_choices=False, scaling=False)
            self.assertEqual({k: int(v) for k, v in got.items()}, want, line)
            phys = msg.decode(data, decode_choices=False)
            for sig in msg.signals:
                self.assertTrue(
                    math.isclose(phys[sig.name], want[sig.name] * sig.scale + sig.offset, abs_tol=1e-9), line
                )
                self.assertGreaterEqual(phys[sig.name], sig.minimum - 1e-9, line)
                self.assertLessEqual(phys[sig.name], sig.maximum + 1e-9, line)
            self.assertEqual(msg.encode(want, scaling=False, strict=True), data, line)

    def test_cantools_encoded_vectors_decode_in_cpp(self) -> None:
        lines = cantools_vectors(self.db)
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            f.write("\n".join(lines) + "\n")
            path = f.name
        try:
            res = subprocess.run([ARGS.golden_tool, "check", path], capture_output=True, text=True)
            print(res.stdout.strip().splitlines()[-1] if res.stdout else res.stderr)
            self.assertEqual(res.returncode, 0, res.stdout + res.stderr)
        finally:
            os.unlink(path)

    def test_committed_golden_file_is_current(self) -> None:
        header = (
            "# Golden vectors encoded by cantools from dbc/skater_box.dbc (physical values),\n"
            "# regenerated by scripts/cantools_crosscheck.py --write-golden. Raw signal values.\n"
        )
        fresh = header + "\n".join(cantools_vectors(self.db)) + "\n"
        if ARGS.write_golden:
            with open(ARGS.golden, "w") as f:
                f.write(fresh)
        with open(ARGS.golden) as f:
            self.assertEqual(f.read(), fresh, "test/golden_vectors.txt is stale: rerun with --write-golden")

    def test_cpp_candump_log_parses_in_cantools(self) -> None:
        log = subprocess.run([ARGS.golden_tool, "log", "vcan0"], check=True, capture_output=True, text=True).stdout
        emitted = subprocess.run([ARGS.golden_tool, "emit"], check=True, capture_output=True, text=True).stdout.split(
            "\n"
        )
        parser = cantools.logreader.Parser(io.StringIO(log))
        n = 0
        for (raw_line, entry), vec in zip(parser.iterlines(keep_unknowns=True), emitted):
            self.assertIsNotNone(entry, f"cantools cannot parse candump line: {raw_line!r}")
            self.assertEqual(entry.channel, "vcan0")
            self.assertEqual(entry.timestamp.timestamp(), 1700000000 + 0.0004 * (n + 1))
            name, hexdata, *kvs = vec.split()
            self.assertEqual(entry.data.hex().upper(), hexdata)
            decoded = self.db.decode_message(entry.frame_id, entry.data, decode_choices=False, scaling=False)
            self.assertEqual(
                {k: int(v) for k, v in decoded.items()}, {k: int(v) for k, v in (kv.split("=") for kv in kvs)}
            )
            n += 1
        self.assertGreater(n, 100)


def write_junit(result: unittest.TestResult, tests: List[str], elapsed: float, path: str) -> None:
    failed: Dict[str, str] = {}
    for case, tb in result.failures + result.errors:
        failed[case.id()] = tb
    cases = []
    for t in tests:
        name = t.split(".")[-1]
        body = ""
        if t in failed:
            body = f"<failure message={quoteattr('cantools cross-check failed')}>{escape(failed[t])}</failure>"
        cases.append(f'  <testcase classname="skater_can.cantools" name="{name}">{body}</testcase>')
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write(
            f'<testsuite name="skater_can_cantools" tests="{len(tests)}" failures="{len(failed)}" '
            f'errors="0" skipped="0" time="{elapsed:.2f}">\n'
        )
        f.write("\n".join(cases) + "\n</testsuite>\n")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--dbc", required=True)
    p.add_argument("--golden-tool", required=True)
    p.add_argument("--golden", required=True, help="committed golden vector file")
    p.add_argument("--write-golden", action="store_true", help="regenerate the golden file")
    p.add_argument("--junit", help="JUnit XML output path")
    p.parse_args(namespace=ARGS)
    suite = unittest.defaultTestLoader.loadTestsFromTestCase(CrossCheck)
    tests = [t.id() for t in suite]
    t0 = time.time()
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    if ARGS.junit:
        write_junit(result, tests, time.time() - t0, ARGS.junit)
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
