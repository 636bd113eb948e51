"""The scripter CLI: works without a ROS master, --help explains the options, writes YAML/bag
+ PNG whose content matches the plan, and refuses bad input with a clear message."""

import os
import subprocess
import sys
import tempfile
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTER = os.path.join(HERE, "..", "scripts", "scripter")


def _env():
    env = dict(os.environ)
    env.pop("ROS_MASTER_URI", None)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:1"  # nothing listens there: no master may be needed
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")
    # absolute PYTHONPATH entries: the tests run the CLI in a temporary directory
    env["PYTHONPATH"] = os.pathsep.join(os.path.abspath(p) for p in env.get("PYTHONPATH", "").split(os.pathsep) if p)
    return env


def run(*args, cwd=None):
    return subprocess.run(
        [sys.executable, SCRIPTER, *args], capture_output=True, text=True, cwd=cwd, env=_env(), timeout=300
    )


TABLE_MARK = "TABLE-BUILT"
# the scripter with Planner.family (every loop table: circles, max-phase shape, Prop. 4) reporting
# each build on stderr: an error printed without the mark came before any table was built
_TRACED = f"""
import runpy, sys
from skater_planner import planner as P
_orig = P.Planner.family
def family(self, method):
    if method not in self._fam:
        print("{TABLE_MARK} " + method, file=sys.stderr, flush=True)
    return _orig(self, method)
P.Planner.family = family
sys.argv = [{SCRIPTER!r}] + sys.argv[1:]
runpy.run_path({SCRIPTER!r}, run_name="__main__")
"""


def run_traced(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-c", _TRACED, *args], capture_output=True, text=True, cwd=cwd, env=_env(), timeout=300
    )


IMPORT_MARK = "HEAVY-IMPORTED:"
HEAVY = ("numpy", "scipy", "urdf_parser_py", "casadi", "matplotlib")
# the scripter as it is, naming at exit the heavy modules it had imported by then (issue 16 part 5:
# a bad file's contents are refused before NumPy, SciPy and the URDF parser, an impossible phase
# before SciPy: what took a refusal to 1-2 s was their import)
_IMPORTS = f"""
import atexit, runpy, sys
atexit.register(lambda: print("{IMPORT_MARK}" + ",".join(m for m in {HEAVY!r} if m in sys.modules), file=sys.stderr))
sys.argv = [{SCRIPTER!r}] + sys.argv[1:]
runpy.run_path({SCRIPTER!r}, run_name="__main__")
"""


def heavy_imports(*args, cwd=None):
    """(exit status, stderr, the heavy modules imported when the scripter exited)."""
    r = subprocess.run(
        [sys.executable, "-c", _IMPORTS, *args], capture_output=True, text=True, cwd=cwd, env=_env(), timeout=300
    )
    line = [ln for ln in r.stderr.splitlines() if ln.startswith(IMPORT_MARK)][-1]
    return r.returncode, r.stderr, set(filter(None, line[len(IMPORT_MARK) :].split(",")))


class TestCli(unittest.TestCase):
    def test_help(self):
        r = run("--help")
        self.assertEqual(r.returncode, 0)
        for word in ("reorient", "loops", "move", "figures"):
            self.assertIn(word, r.stdout)
        r = run("reorient", "--help")
        for opt in (
            "--by",
            "--to",
            "--shape",
            "--model",
            "--method",
            "--margin",
            "--max-velocity",
            "--max-acceleration",
            "--start",
            "--out",
            "--png",
            "--knot-tolerance",
            "--k-override",
        ):
            self.assertIn(opt, r.stdout)

    def test_reorient_yaml_png_and_bag(self):
        with tempfile.TemporaryDirectory() as d:
            r = run("reorient", "--by", "0.5", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(d, "script.yaml")) as f:
                s = yaml.safe_load(f)
            self.assertTrue(os.path.getsize(os.path.join(d, "script.png")) > 1000)
            self.assertEqual(s["trajectory"]["joint_names"], ["arm1_joint", "arm2_joint"])
            self.assertAlmostEqual(s["predicted_final_psi3"], 0.5, places=9)
            self.assertAlmostEqual(s["predicted_psi3"][-1], 0.5, places=9)
            self.assertEqual(s["model"], "pinned")
            self.assertGreaterEqual(s["loop_count"], 1)
            r = run(
                "reorient",
                "--to",
                "-3.14159",
                "--shape",
                "2",
                "4",
                "--model",
                "free",
                "--out",
                "r.bag",
                "--no-png",
                cwd=d,
            )
            self.assertEqual(r.returncode, 0, r.stderr)
            import rosbag

            with rosbag.Bag(os.path.join(d, "r.bag")) as bag:
                msgs = [m for _, m, _ in bag.read_messages()]
            self.assertEqual(len(msgs), 1)
            import math

            self.assertAlmostEqual(math.remainder(msgs[0].predicted_final_psi3 + 3.14159, 2 * math.pi), 0.0, places=9)
            self.assertAlmostEqual(msgs[0].target_psi3, msgs[0].predicted_final_psi3, places=9)
            self.assertEqual(msgs[0].model, "free")
            r = run("move", "--shape", "2", "4", "--out", "m.yaml", "--no-png", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            r = run("loops", "--count", "2", "--phase", "-0.1", "--out", "l.yaml", "--no-png", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)

    def test_friction_aware_reorient(self):
        """--friction rig and --friction FILE (the same model written as identify_friction writes
        it) give the same script, whose predicted psi3 at rest is the target within the
        tolerance; bad uses are refused naming the option, the path or the key."""
        from skater_description.model import load_rig
        from skater_planner.friction import FreeJointParams
        from skater_planner.models import default_urdf

        fast = ("--max-velocity", "5", "--max-acceleration", "60", "--no-png")
        with tempfile.TemporaryDirectory() as d:
            r = run("reorient", "--by", "1.0", "--friction", "rig", *fast, "--out", "rig.yaml", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("friction model (rig)", r.stdout)
            with open(os.path.join(d, "rig.yaml")) as f:
                s = yaml.safe_load(f)
            self.assertEqual(s["model"], "pinned+friction")
            self.assertLessEqual(abs(s["predicted_final_psi3"] - 1.0), 5e-5)  # --friction-tolerance default
            model = FreeJointParams.for_rig(load_rig(default_urdf())).as_mapping()
            with open(os.path.join(d, "fit.yaml"), "w") as f:
                yaml.safe_dump(model, f)
            r = run("reorient", "--by", "1.0", "--friction", "fit.yaml", *fast, "--out", "file.yaml", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(d, "file.yaml")) as f:
                t = yaml.safe_load(f)
            self.assertEqual(t["trajectory"], s["trajectory"])
            self.assertEqual(t["predicted_final_psi3"], s["predicted_final_psi3"])
            # frictionless, the same request plans another script
            r = run("reorient", "--by", "1.0", *fast, "--out", "geo.yaml", cwd=d)
            with open(os.path.join(d, "geo.yaml")) as f:
                self.assertNotEqual(yaml.safe_load(f)["trajectory"], s["trajectory"])
            with open(os.path.join(d, "typo.yaml"), "w") as f:
                yaml.safe_dump(dict(model, **{"free_joint/coulomb": 1e-4}), f)
            for args, words in (
                (("--friction", "nosuch.yaml"), ("--friction", "nosuch.yaml", "does not exist")),
                (("--friction", "typo.yaml"), ("typo.yaml", "free_joint/coulomb", "unknown")),
                (("--friction", "rig", "--model", "free"), ("--friction", "pinned", "free")),
                (("--friction", "rig", "--friction-tolerance", "1"), ("tolerance", "1")),
            ):
                r = run("reorient", "--by", "1.0", *args, *fast, "--out", "bad.yaml", cwd=d)
                self.assertEqual(r.returncode, 2, (args, r.stdout, r.stderr))
                for w in words:
                    self.assertIn(w, r.stderr, args)
                self.assertNotIn("Traceback", r.stderr)
            r = run("loops", "--count", "2", "--phase", "0.1", "--friction", "rig", "--out", "bad.yaml", cwd=d)
            self.assertEqual(r.returncode, 2)
            self.assertIn("--friction applies to reorient and move", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "bad.yaml")))

    def test_bad_input(self):
        with tempfile.TemporaryDirectory() as d:
            r = run("reorient", "--by", "nan", cwd=d)
            self.assertEqual(r.returncode, 2)
            self.assertIn("nan", r.stderr)
            r = run("move", "--shape", "0.5", "3", cwd=d)
            self.assertEqual(r.returncode, 2)
            self.assertIn("0.5", r.stderr)
            self.assertIn("0.898", r.stderr)
            r = run("reorient", "--by", "1", "--margin", "5", cwd=d)
            self.assertEqual(r.returncode, 2)
            self.assertIn("margin", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "script.yaml")))

    def test_tracing_sees_tables(self):
        """The table-build mark works: a valid request builds its table (so its absence below means
        something); --margin 0 with max_phase returns (it looped forever on SLSQP's runaway centre)."""
        with tempfile.TemporaryDirectory() as d:
            r = run_traced("reorient", "--by", "0.3", "--method", "max_phase", "--margin", "0", "--no-png", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn(TABLE_MARK + " max_phase", r.stderr)

    def _refused_early(self, args, words, cwd):
        r = run_traced(*args, cwd=cwd)
        self.assertEqual(r.returncode, 2, (args, r.stderr))
        self.assertNotIn("Traceback", r.stderr, args)
        self.assertTrue(r.stderr.startswith("scripter: error: "), (args, r.stderr))
        for w in words:
            self.assertIn(w, r.stderr, args)
        self.assertNotIn(TABLE_MARK, r.stderr, args)  # refused before any table was built
        return r

    def test_bad_files_refused_before_tables(self):
        """Issue 16 part 5: every bad path or file is exit 2 with its name, before any table."""
        with tempfile.TemporaryDirectory() as d:
            missing = os.path.join(d, "nope", "skater.urdf")
            notyaml = os.path.join(d, "bad.yaml")
            with open(notyaml, "w") as f:
                f.write("k: {k11: 1\n  bad")
            notmap = os.path.join(d, "list.yaml")
            with open(notmap, "w") as f:
                f.write("k: [1, 2]\n")
            nonnum = os.path.join(d, "nonnum.yaml")
            with open(nonnum, "w") as f:
                f.write("k: {k11: abc, k12: 0, k13: 0, k22: 1, k23: 0, k33: 1}\n")
            short = os.path.join(d, "short.yaml")
            with open(short, "w") as f:
                f.write("k: {k11: 1.0}\n")
            badurdf = os.path.join(d, "bad.urdf")
            with open(badurdf, "w") as f:
                f.write("<robot")
            notrobot = os.path.join(d, "notrobot.urdf")
            with open(notrobot, "w") as f:
                f.write("<sdf/>")
            nojoint = os.path.join(d, "nojoint.urdf")
            with open(nojoint, "w") as f:
                f.write('<robot name="x"><link name="a"/></robot>')
            infinite = os.path.join(d, "inf.yaml")
            with open(infinite, "w") as f:
                f.write("k: {k11: .inf, k12: 0, k13: 0, k22: 1, k23: 0, k33: 1}\n")
            notpd = os.path.join(d, "notpd.yaml")
            with open(notpd, "w") as f:
                f.write("k: {k11: 1.0, k12: 0.0, k13: 0.0, k22: -1.0, k23: 0.0, k33: 1.0}\n")
            cases = [
                (["--urdf", missing], [missing, "does not exist"]),
                (["--urdf", d], [d, "is a directory"]),
                (["--urdf", badurdf], [badurdf, "not well-formed XML", "line 1, column 0"]),
                (["--urdf", notrobot], [notrobot, "<sdf>", "not <robot>"]),
                (["--urdf", nojoint], [nojoint, "free_joint"]),
                (["--k-override", missing], [missing, "does not exist"]),
                (["--k-override", d], [d, "is a directory"]),
                (["--k-override", notyaml], [notyaml, "not valid YAML"]),
                (["--k-override", notmap], [notmap, "expected a mapping"]),
                (["--k-override", nonnum], [nonnum, "k11 = 'abc' is not a number"]),
                (["--k-override", short], [short, "lacks"]),
                (["--k-override", infinite], [infinite, "k11 = inf", "not finite"]),
                (["--k-override", notpd], [notpd, "not positive definite"]),
                (["--out", os.path.join(d, "nodir", "s.yaml")], [os.path.join(d, "nodir"), "does not exist"]),
                (["--out", os.path.join(d, "s.txt")], ["s.txt", ".yaml"]),
                (["--out", d + "/"], ["is a directory"]),
                (["--png", os.path.join(d, "nodir", "s.png")], [os.path.join(d, "nodir"), "does not exist"]),
            ]
            for extra, words in cases:
                self._refused_early(["reorient", "--by", "0.5", *extra], words, d)
            self._refused_early(
                ["figures", "--outdir", os.path.join(d, "a", "b")], [os.path.join(d, "a"), "does not exist"], d
            )
            self._refused_early(["figures", "--outdir", notyaml], [notyaml, "not a directory"], d)
            self.assertEqual(
                sorted(os.listdir(d)),
                sorted(
                    [
                        "bad.yaml",
                        "list.yaml",
                        "nonnum.yaml",
                        "short.yaml",
                        "bad.urdf",
                        "notrobot.urdf",
                        "nojoint.urdf",
                        "inf.yaml",
                        "notpd.yaml",
                    ]
                ),
            )
            # a file's contents are refused before the heavy imports (what made a refusal take 1-2 s)
            for extra, words in (
                (["--k-override", nonnum], ["k11 = 'abc'"]),
                (["--k-override", short], ["lacks"]),
                (["--k-override", infinite], ["not finite"]),
                (["--urdf", badurdf], ["well-formed"]),
                (["--urdf", notrobot], ["<robot>"]),
            ):
                code, err, heavy = heavy_imports("reorient", "--by", "0.5", *extra, cwd=d)
                self.assertEqual(code, 2, err)
                for w in words:
                    self.assertIn(w, err)
                self.assertEqual(heavy, set(), (extra, err))

    def test_bad_values_refused_before_tables(self):
        """Impossible phases and scripts too long to write are refused from cheap bounds before
        any table (run time bounded for every option); --by is exact, never wrapped."""
        with tempfile.TemporaryDirectory() as d:
            for method in ("sinusoid", "max_phase", "min_effort"):
                self._refused_early(["reorient", "--by", "1e9", "--method", method], ["1e+09", "max_loops = 200"], d)
                self._refused_early(
                    ["loops", "--count", "2", "--phase", "5", "--method", method], ["phase per loop 5 rad exceeds"], d
                )
            # the phase bound needs the model (NumPy), not SciPy's optimisers or the loop tables
            for args in (
                ["reorient", "--by", "1e9"],
                ["loops", "--count", "2", "--phase", "5"],
                ["move", "--shape", "0.5", "3"],
            ):
                code, err, heavy = heavy_imports(*args, cwd=d)
                self.assertEqual(code, 2, err)
                self.assertNotIn("scipy", heavy, (args, err))
                self.assertNotIn("matplotlib", heavy, (args, err))
            self._refused_early(
                ["reorient", "--by", "0.5", "--max-acceleration", "1e-9"], ["max_acceleration = 1e-09", "max_knots"], d
            )
            self._refused_early(
                ["reorient", "--by", "0.5", "--max-velocity", "1e-6"], ["max_velocity = 1e-06", "max_knots"], d
            )
            self.assertEqual(os.listdir(d), [])
            # beyond pi: the exact turn (the old scripter turned 2.0 - 2 pi = -4.28 rad without a word)
            r = run("reorient", "--by", "4", "--no-png", cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(d, "script.yaml")) as f:
                s = yaml.safe_load(f)
            self.assertAlmostEqual(s["predicted_final_psi3"] - s["predicted_psi3"][0], 4.0, places=9)


if __name__ == "__main__":
    unittest.main()
