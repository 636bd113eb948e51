"""Unit tests of skater_bringup's ROS-free core: the closed loop, the view helpers, loop splitting."""

import math
import os
import unittest

import numpy as np
import yaml

from skater_bringup import analysis, experiment, view
from skater_bringup.experiment import ABSOLUTE, RELATIVE, ScriptResult


class FakeRig:
    """psi3 changes by gain * requested + bias (an uncertain plant), the planner targets exactly."""

    def __init__(self, gain, bias=0.0):
        self.psi3, self.gain, self.bias, self.calls = 0.3, gain, bias, []

    def execute(self, kind, mode, value):
        self.calls.append((kind, mode, value))
        start = self.psi3
        target = start + value if mode == RELATIVE else value
        req = experiment.wrap(target - start)
        self.psi3 = start + self.gain * req + self.bias
        return ScriptResult(kind, target, start, target, self.psi3)


class ClosedLoop(unittest.TestCase):
    def test_converges_with_identified_gain(self):
        rig = FakeRig(1.8, 0.002)
        st = experiment.run_experiment([math.pi / 2, -math.pi / 4], rig.execute, 0.005, 3)
        for s in st:
            self.assertTrue(s.converged, [x.error for x in s.scripts])
            self.assertLessEqual(s.corrections, 3)
            self.assertAlmostEqual(s.target_psi3, s.scripts[0].target_psi3)
        self.assertAlmostEqual(st[1].target_psi3, st[0].scripts[0].target_psi3 - math.pi / 4 + st[0].final.error)

    def test_offset_is_identified_from_the_corrections(self):
        # every script falls 6 mrad short whatever it asks (the body creeps while the arms are
        # held): the gain alone never gets within 3 mrad; the offset is learnt from correction 1
        rig = FakeRig(1.0, -0.006)
        st = experiment.run_step(1.0, rig.execute, 0.003, 3)
        self.assertTrue(st.converged, [x.error for x in st.scripts])
        self.assertEqual(st.corrections, 2)
        self.assertAlmostEqual(st.scripts[2].offset, -0.006, delta=1e-4)
        self.assertLess(abs(st.final.error), 1e-4)
        # ... and the gain-only rule (offset forced to 0) fails on the same plant
        r0 = experiment.OFFSET_MAX
        try:
            experiment.OFFSET_MAX = 0.0
            rig = FakeRig(1.0, -0.006)
            self.assertFalse(experiment.run_step(1.0, rig.execute, 0.003, 3).converged)
        finally:
            experiment.OFFSET_MAX = r0

    def test_offset_is_the_mean_residual_of_corrections_only(self):
        o = ScriptResult("open", 1.0, 0.0, 1.0, 0.9)
        o.requested = 1.0
        c1 = ScriptResult("correction", 1.0, 0.9, 1.0, 0.99)
        c1.requested = 0.1
        c2 = ScriptResult("correction", 1.0, 0.99, 1.0, 0.995)
        c2.requested = 0.01
        self.assertEqual(experiment.identified_offset([o], 0.9), 0.0)
        self.assertAlmostEqual(experiment.identified_offset([o, c1, c2], 0.9), ((0.09 - 0.09) + (0.005 - 0.009)) / 2)
        c2.measured_psi3 = 5.0
        self.assertEqual(experiment.identified_offset([o, c2], 1.0), experiment.OFFSET_MAX)

    def test_plain_correction_fails_on_a_plant_that_overshoots(self):
        # gain 1.8: the plain residual overshoots by 80 % each time: |e| shrinks only by 0.8 per try
        rig = FakeRig(1.8)
        st = experiment.run_step(1.0, rig.execute, 0.005, 3, adaptive=False)
        self.assertFalse(st.converged)
        self.assertEqual(st.corrections, 3)
        self.assertTrue(all(c[1] == ABSOLUTE for c in rig.calls[1:]))

    def test_exact_plant_needs_no_correction(self):
        rig = FakeRig(1.0)
        st = experiment.run_step(-3.0, rig.execute, 0.005, 3)
        self.assertEqual(st.corrections, 0)
        self.assertTrue(st.converged)

    def test_gain_is_clamped_and_weighted_by_size(self):
        r = ScriptResult("open", 1.0, 0.0, 1.0, -5.0)
        r.requested = 1.0
        self.assertEqual(experiment.identified_gain([r]), experiment.GAIN_RANGE[0])
        r.requested = math.nan
        self.assertEqual(experiment.identified_gain([r]), 1.0)
        big = ScriptResult("open", 1.5, 0.0, 1.5, 1.45)
        big.requested = 1.5
        stuck = ScriptResult("correction", 1.5, 1.45, 1.5, 1.45)  # stiction swallowed a tiny request
        stuck.requested = 0.01
        neg = ScriptResult("correction", 1.5, 1.45, 1.43, 1.43)
        neg.requested = -0.02
        self.assertAlmostEqual(experiment.identified_gain([big, stuck, neg]), (1.45 + 0.0 + 0.02) / 1.53)

    def test_bad_config_names_the_value(self):
        for args, word in (
            (([], 0.005, 3), "no steps"),
            (([math.nan], 0.005, 3), "nan"),
            (([1.0], 0.0, 3), "tolerance = 0.0"),
            (([1.0], 0.005, 99), "max_corrections = 99"),
        ):
            with self.assertRaises(ValueError) as c:
                experiment.check_config(*args)
            self.assertIn(word, str(c.exception))

    def test_knot_limit_distance(self):
        d = experiment.knot_limit_distance([(1.0, 2.0), (0.9, 5.0)], (0.848, 0.848), (5.37, 5.37))
        self.assertAlmostEqual(d, 0.052)
        self.assertLess(experiment.knot_limit_distance([(0.8, 2.0)], (0.848, 0.848), (5.37, 5.37)), 0)


class Recorder(unittest.TestCase):
    TOPICS = ["/joint_states", "/planner/script", "/experiment/log"]

    def test_ready_when_subscribed_and_connected_to_every_live_publisher(self):
        subs = {t: ["/other", "/rec"] for t in self.TOPICS}
        pubs = {
            "/joint_states": ["/skater_driver"],
            "/planner/script": ["/planner", "/dead"],
            "/experiment/log": ["/experiment"],
        }
        uris = {"/skater_driver": "http://a:1/", "/planner": "http://b:2/", "/dead": None, "/experiment": "http://c:3/"}
        conns = [
            ("/joint_states", "http://a:1/"),
            ("/planner/script", "http://b:2/"),
            ("/experiment/log", "http://c:3/"),
        ]
        self.assertEqual(experiment.recorder_not_ready("/rec", self.TOPICS, subs, pubs, uris, conns), [])
        # not yet subscribed to one topic, not yet connected to one publisher
        subs["/planner/script"] = ["/other"]
        got = experiment.recorder_not_ready("/rec", self.TOPICS, subs, pubs, uris, conns[:1])
        self.assertEqual(
            got,
            [
                "/planner/script: not subscribed",
                "/experiment/log: not connected to its publisher /experiment (http://c:3/)",
            ],
        )
        # another node's subscription is not the recorder's
        self.assertIn(
            "/joint_states: not subscribed",
            experiment.recorder_not_ready("/rec2", self.TOPICS, subs, pubs, uris, conns),
        )


class Balanced(unittest.TestCase):
    def test_balanced_shape_has_the_centre_of_mass_on_the_pivot(self):
        from skater_description.model import load_rig
        from skater_planner.models import default_urdf

        rig = load_rig(default_urdf())
        lo, hi = (0.898, 0.898), (5.32, 5.32)
        g = np.linspace(lo[0], hi[0], 300)
        pts = [(a, b) for a in g for b in g if np.linalg.norm(rig.mass_moment(a, b)) < 2e-3]
        self.assertTrue(pts)
        # from the two families' loop centres (an SQP on both equations failed from the max_phase
        # one: their Jacobian has rank 1 on the balanced set), the box centre (on the set), a corner
        for near in ((3.846, 2.372), (3.93652124, 2.28289695), (3.109, 3.109), (1.0, 5.0)):
            p = experiment.balanced_shape(rig, near, lo, hi)
            self.assertLess(np.linalg.norm(rig.mass_moment(*p)), 1e-9)
            self.assertTrue(all(lo[i] <= p[i] <= hi[i] for i in range(2)), p)
            # brute force over the box: the nearest balanced grid point is no nearer
            # (grid points within 2e-3 kg m: <= 0.045 rad off)
            d = min(math.hypot(a - near[0], b - near[1]) for a, b in pts)
            self.assertLessEqual(math.hypot(p[0] - near[0], p[1] - near[1]), d + 0.05, near)
        # the mass moment is an independent sum over the URDF bodies: at psi = 0 the arms point inward
        m0 = rig.mass_moment(0.0, 0.0)
        exp = sum(b.mass * (np.asarray(b.pivot) + np.asarray(b.com)) for b in (rig.arm1, rig.middle, rig.arm2))
        self.assertTrue(np.allclose(m0, exp))


class View(unittest.TestCase):
    def test_ghost_uses_prediction_only_while_a_script_runs(self):
        p = view.PredictedHeading([0.0, 1.0, 2.0], [0.0, 0.5, 0.7])
        self.assertEqual(view.ghost_joint_state((1.0, 2.0), 9.0, -1.0, p), (1.0, 2.0, 9.0))
        self.assertAlmostEqual(view.ghost_joint_state((1.0, 2.0), 9.0, 1.5, p)[2], 0.6)
        self.assertEqual(view.ghost_joint_state((1.0, 2.0), 9.0, 1.5, None)[2], 9.0)
        with self.assertRaises(ValueError):
            view.PredictedHeading([0.0, 0.0], [1.0, 2.0])

    def test_trail_spirals_outwards(self):
        t = view.HeadingTrail(0.3, 0.02, 0.01)
        for a in np.linspace(0.0, 4 * math.pi, 2000):
            t.add(a)
        self.assertFalse(t.add(4 * math.pi + 1e-4))  # below the step
        r = [math.hypot(*p) for p in t.points]
        self.assertAlmostEqual(r[0], 0.3)
        self.assertAlmostEqual(r[-1], 0.34, places=4)
        self.assertTrue(all(b >= a for a, b in zip(r, r[1:])))


class Loops(unittest.TestCase):
    def test_loop_boundaries_split_a_planned_script_into_its_loops(self):
        from skater_description.model import inertia_coefficients, load_rig
        from skater_planner.friction import BodyModel, FreeJointParams
        from skater_planner.models import default_urdf
        from skater_planner.planner import Planner, PlannerConfig
        from skater_planner.systems import SkaterSystem

        rig = load_rig(default_urdf())
        k = inertia_coefficients(rig, "pinned")
        sysm = SkaterSystem(k, "pinned")
        plan = Planner(sysm, PlannerConfig.from_rig(rig)).plan_reorient([2.0, 4.2, 0.0], 1.5, relative=True)
        kn = plan.knots(sysm)
        sd = analysis.ScriptData(
            kn["t"],
            kn["pos"],
            kn["vel"],
            kn["psi3"],
            plan.loop_count,
            plan.phase_per_loop,
            "sinusoid",
            plan.target_psi3,
        )
        tb = analysis.loop_boundaries(sd)
        self.assertEqual(len(tb), plan.loop_count + 1)
        for t in tb:  # each boundary is where the path passes through the loop's start shape
            p = np.array([np.interp(t, sd.t, sd.pos[:, j]) for j in range(2)])
            self.assertLess(np.linalg.norm(p - sd.pos[np.searchsorted(sd.t, tb[0])]), 0.05, t)
        # "measured": a rig that is not the planner's model (the free-floating k_ij, k13 != 0, where
        # the plan is pinned) driven by the script, sampled at 2500 Hz, plus a drift of 0.02 rad/s
        # that only the measurement has; the samples' bag times are not their script times
        k_rig = inertia_coefficients(rig, "free")
        body = BodyModel(k_rig, rig, FreeJointParams())
        h = 4e-4
        ts = np.arange(0.0, plan.script.duration, h)
        drift = 0.02
        psi = body.simulate(plan.script, 0.0).at(ts) + drift * ts
        run = analysis.Run(sd, 100.0 + ts, ts, psi, plan.script.eval(ts)[0].T)
        rows = analysis.per_loop_phases(run)
        self.assertEqual(len(rows), plan.loop_count)
        # the measured side reads psi3 between samples: linear interpolation misses by at most
        # h^2/8 max|psi3''| at each of the loop's two ends
        psi_dd = float(np.max(np.abs(np.diff(psi, 2)))) / h**2  # [rad/s^2]
        tol = 2 * h**2 / 8 * psi_dd
        rig_sys = SkaterSystem(k_rig, "free")
        for r, t0, t1 in zip(rows, tb[:-1], tb[1:]):
            # the knots' predicted psi3 reproduces the loop's phase (independent: line integral)
            self.assertAlmostEqual(r["predicted"], plan.phase_per_loop, delta=3e-3)  # boundaries at knot resolution
            self.assertEqual(r["frictionless"], plan.phase_per_loop)
            # the measured phase is the rig's over the same loop, computed independently: the line
            # integral of the rig's b . dpsi along the script (eq. 3.3, trapezoid rule on 20001
            # points) plus the drift; it is far from the prediction, so a mix-up of the two shows
            tt = np.linspace(t0, t1, 20001)
            p, v, _ = plan.script.eval(tt)
            b1, b2 = rig_sys.b(p[0], p[1])
            f = b1 * v[0] + b2 * v[1]
            want = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(tt))) + drift * (t1 - t0)
            self.assertAlmostEqual(r["measured"], want, delta=tol)
            self.assertGreater(abs(r["measured"] - r["predicted"] - drift * (t1 - t0)), 100 * tol)

    def test_loop_boundaries_follow_loops_of_unequal_duration(self):
        # three turns of a circle through q at a non-uniform rate (theta = 3 turns x (1 - cos(pi s)) / 2,
        # s = t / T): the turns take 2.35, 1.30, 2.35 s, so an equal division of the loop segment
        # (the fallback when the passes through q are not found) misses the inner boundaries by 0.35 s
        dt, T, n = 0.01, 6.0, 3
        q, c, p0 = np.array([3.0, 2.0]), np.array([3.0, 2.5]), np.array([2.0, 2.0])

        def transfer(a, b, dur):
            s = np.arange(0.0, dur + dt / 2, dt) / dur
            g, dg = (1 - np.cos(np.pi * s)) / 2, np.pi / 2 * np.sin(np.pi * s) / dur
            return a + np.outer(g, b - a), np.outer(dg, b - a)

        s = np.arange(0.0, T + dt / 2, dt) / T
        th = 2 * np.pi * n * (1 - np.cos(np.pi * s)) / 2
        dth = 2 * np.pi * n * np.pi / 2 * np.sin(np.pi * s) / T
        r, th0 = 0.5, -np.pi / 2  # q = c + r (cos th0, sin th0)
        loop = c + r * np.stack([np.cos(th0 + th), np.sin(th0 + th)], axis=1)
        dloop = r * dth[:, None] * np.stack([-np.sin(th0 + th), np.cos(th0 + th)], axis=1)
        (a, da), (b, db) = transfer(p0, q, 1.0), transfer(q, p0, 1.0)
        pos = np.concatenate([a, loop[1:], b[1:]])
        vel = np.concatenate([da, dloop[1:], db[1:]])
        vel[np.linalg.norm(vel, axis=1) < 1e-6] = 0.0  # the segment ends: at rest
        t = dt * np.arange(len(pos))
        sd = analysis.ScriptData(t, pos, vel, np.zeros(len(t)), n, 0.1, "loops", 0.0)
        # the turns start where theta = 2 pi k: s = arccos(1 - 2 k / n) / pi
        want = 1.0 + T * np.arccos(1 - 2 * np.arange(n + 1) / n) / np.pi
        equal = np.linspace(1.0, 1.0 + T, n + 1)
        self.assertGreater(np.max(np.abs(want - equal)), 0.3)  # the case tells the two apart
        np.testing.assert_allclose(analysis.loop_boundaries(sd), want, atol=dt)


class ClockOffset(unittest.TestCase):
    def test_finds_the_lag_of_the_truth_stamps(self):
        te = np.arange(0.0, 10.0, 4e-4)

        def g(t):
            return 0.3 * np.sin(2.0 * t) + 0.05 * t

        enc = np.floor(g(te) / 3.1e-3) * 3.1e-3  # quantised like the encoder
        tt = np.arange(0.0, 10.0, 0.02)
        truth = g(tt + 0.137)  # stamps 0.137 s late
        self.assertAlmostEqual(analysis.clock_offset(tt, truth, te, enc), 0.137, delta=0.004)
        self.assertEqual(analysis.clock_offset(tt, np.zeros_like(tt), te, np.zeros_like(te)), 0.0)


def synthetic_record(n=8, per=200, id0=40):
    """An experiment of n scripts as its bag would hold it: script k (1..n) targets 0.1 k rad, has
    stamp k s + 123 ns, driver script_id id0 + k (a driver that ran scripts before), and its
    samples are cycles 10000 k .. 10000 k + per - 1; the summary lists them in one step."""
    scripts, entries = [], []
    t, cyc, st, psi = [], [], [], []
    for k in range(1, n + 1):
        kt = np.linspace(0.0, 0.2, 5)
        scripts.append(
            analysis.ScriptData(
                kt,
                np.zeros((5, 2)),
                np.zeros((5, 2)),
                np.linspace(0.1 * (k - 1), 0.1 * k, 5),
                0,
                0.0,
                "sinusoid",
                0.1 * k,
                stamp=k * 1000000000 + 123,
            )
        )
        c = 10000 * k + np.arange(per)
        cyc.append(c)
        t.append(c * 4e-4)
        st.append(np.arange(per) * 4e-4)
        psi.append(np.linspace(0.1 * (k - 1), 0.1 * k, per))
        entries.append(
            {
                "kind": "open" if k == 1 else "correction",
                "ok": True,
                "target_psi3": 0.1 * k,
                "measured_psi3": 0.1 * k + 0.001 * k,
                "script_id": id0 + k,
                "script_stamp": k * 1000000000 + 123,
                "first_cycle": int(c[0]),
                "last_cycle": int(c[-1]),
                "samples": per,
                "message": "",
            }
        )
    samples = {
        "t": np.concatenate(t),
        "cycle": np.concatenate(cyc).astype(np.uint64),
        "script_time": np.concatenate(st),
        "psi3": np.concatenate(psi),
    }
    samples["q"] = np.zeros((len(samples["t"]), 2))
    return scripts, samples, {"steps": [{"delta": 0.8, "scripts": entries}]}


def index_of(scripts, samples, summaries):
    return analysis.RecordIndex([sc.stamp for sc in scripts], samples["cycle"], summaries)


class Record(unittest.TestCase):
    """The completeness check (the experiment's and plot_experiment's) and matching runs to scripts."""

    def test_a_complete_record_misses_nothing(self):
        scripts, samples, summary = synthetic_record()
        self.assertEqual(analysis.missing_records(index_of(scripts, samples, [summary]), summary), [])
        self.assertEqual(analysis.missing_records(index_of(scripts, samples, [summary])), [])  # the bag's own summary

    def test_a_recorder_killed_mid_run_is_reported(self):
        # killed after script 5's message: scripts 6-8 are not in the bag, nor is a recorded summary;
        # the driver's samples (saved by the driver, merged afterwards) are all there
        scripts, samples, summary = synthetic_record()
        idx = index_of(scripts[:5], samples, [])
        missing = analysis.missing_records(idx, summary)
        self.assertEqual(len(missing), 4, missing)
        self.assertIn("the summary (/experiment/summary)", missing[0])
        for line, k in zip(missing[1:], (6, 7, 8)):
            self.assertIn(f"script {k} (correction, driver script_id {40 + k})", line)
            self.assertIn("/planner/script message", line)
        # without the summary to go by, the check still says that it cannot list the scripts
        self.assertEqual(len(analysis.missing_records(idx)), 2)

    def test_missing_samples_are_counted_per_script(self):
        scripts, samples, summary = synthetic_record()
        keep = ~((samples["cycle"] >= 30050) & (samples["cycle"] < 30080))  # 30 of script 3's samples
        samples = {k: v[keep] for k, v in samples.items()}
        summary["steps"][0]["scripts"][5]["samples"] = 0  # script 6: save_data failed
        summary["steps"][0]["scripts"][5]["message"] = " save_data failed: disk full"
        missing = analysis.missing_records(index_of(scripts, samples, [summary]), summary)
        self.assertEqual(len(missing), 2, missing)
        self.assertIn("script 3", missing[0])
        self.assertIn("30 of its 200 samples (cycles 30000..30199)", missing[0])
        self.assertIn("script 6", missing[1])
        self.assertIn("disk full", missing[1])

    def test_unplanned_and_failed_scripts_need_no_record(self):
        scripts, samples, summary = synthetic_record(3)
        e = summary["steps"][0]["scripts"]
        e[1].update(script_stamp=0, samples=0, ok=False)  # the planner refused it: never published
        e[2].update(samples=0, ok=False)  # the driver did not complete it: its message only
        idx = index_of([scripts[0], scripts[2]], {k: v[:200] for k, v in samples.items()}, [summary])
        self.assertEqual(analysis.missing_records(idx, summary), [])
        e[2]["script_stamp"] = 77
        self.assertIn("script 3", analysis.missing_records(idx, summary)[0])

    def test_an_older_summary_is_named(self):
        scripts, samples, summary = synthetic_record(2)
        del summary["steps"][0]["scripts"][1]["first_cycle"]
        missing = analysis.missing_records(index_of(scripts, samples, [summary]), summary)
        self.assertEqual(len(missing), 1)
        self.assertIn("script 2", missing[0])
        self.assertIn("first_cycle", missing[0])

    def test_runs_are_matched_to_scripts_by_id_not_order(self):
        # the bag: the recorder subscribed late, the first 3 of 8 scripts are not in it,
        # the merged samples hold all 8 runs
        scripts, samples, summary = synthetic_record()
        in_bag = scripts[3:]
        # pairing the sample blocks with the scripts in order puts script 4 on run 1: the case
        # tells the two apart
        first_block = samples["cycle"] < 20000
        self.assertNotAlmostEqual(float(samples["psi3"][first_block][-1]), in_bag[0].target)
        runs = analysis.match_runs(samples, in_bag, summary)
        self.assertEqual([r.number for r in runs], [4, 5, 6, 7, 8])
        self.assertEqual([r.script_id for r in runs], [44, 45, 46, 47, 48])
        for r in runs:
            self.assertIs(r.script, scripts[r.number - 1])
            self.assertAlmostEqual(float(r.psi3[-1]), r.script.target)  # the run ends where its script aims
            self.assertEqual(len(r.t), 200)
            self.assertAlmostEqual(float(r.t[0]), 10000 * r.number * 4e-4)
        ex = analysis.Experiment(0.0, samples, {}, in_bag, runs, summary)
        # the measured change of each run comes from its own summary entry
        for r, (start, change) in zip(runs, analysis.measured_changes(ex)):
            self.assertAlmostEqual(start + change, 0.101 * r.number)
        self.assertEqual(len(analysis.missing_records(index_of(in_bag, samples, [summary]), summary)), 3)


def _write_bag(path, scripts, samples, summary):
    """A bag as the experiment writes it (skater_msgs messages), from synthetic_record()."""
    import genpy
    import rosbag
    from skater_msgs.msg import ControllerState, JointScript
    from std_msgs.msg import String
    from trajectory_msgs.msg import JointTrajectoryPoint

    with rosbag.Bag(path, "w") as b:
        for sc in scripts:
            m = JointScript()
            m.header.stamp = genpy.Time(nsecs=sc.stamp)
            m.trajectory.joint_names = ["arm1_joint", "arm2_joint"]
            m.trajectory.points = [
                JointTrajectoryPoint(
                    positions=list(p),
                    velocities=list(v),
                    accelerations=[0.0, 0.0],
                    time_from_start=genpy.Duration.from_sec(t),
                )
                for t, p, v in zip(sc.t, sc.pos, sc.vel)
            ]
            m.predicted_psi3, m.target_psi3, m.method = list(sc.psi3), sc.target, sc.method
            b.write("/planner/script", m, m.header.stamp)
        for i in range(len(samples["t"])):
            m = ControllerState()
            m.header.stamp = genpy.Time.from_sec(100.0 + float(samples["t"][i]))
            m.header.frame_id = "x" * (i % 3)  # the raw reader must skip a frame_id of any length
            m.cycle = int(samples["cycle"][i])
            m.script_time = float(samples["script_time"][i])
            m.psi3 = float(samples["psi3"][i])
            b.write("/skater_driver/samples", m, m.header.stamp)
        if summary is not None:
            b.write("/experiment/summary", String(yaml.safe_dump(summary)), genpy.Time(200))


def _have_msgs():
    try:
        import rosbag  # noqa: F401
        import skater_msgs.msg  # noqa: F401

        return True
    except ImportError:
        return False


@unittest.skipUnless(_have_msgs(), "needs rosbag and skater_msgs (source devel/setup.bash)")
class RecordBag(unittest.TestCase):
    """The same on bag files: the experiment's index_bag, analysis.load and plot_experiment."""

    def setUp(self):
        import tempfile

        self.dir = tempfile.mkdtemp(prefix="skater_record_")
        self.addCleanup(__import__("shutil").rmtree, self.dir, True)

    def plot(self, *args):
        import contextlib
        import importlib.machinery
        import io
        import types

        path = os.path.join(os.path.dirname(__file__), "..", "scripts", "plot_experiment")
        loader = importlib.machinery.SourceFileLoader("plot_experiment_script", path)
        mod = types.ModuleType(loader.name)
        loader.exec_module(mod)
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = mod.main(list(args))
        return code, err.getvalue()

    def test_index_bag_reads_what_the_bag_holds(self):
        scripts, samples, summary = synthetic_record(3)
        bag = os.path.join(self.dir, "experiment.bag")
        _write_bag(bag, scripts, samples, summary)
        idx = analysis.index_bag(bag)
        self.assertEqual(idx.script_stamps, [sc.stamp for sc in scripts])
        np.testing.assert_array_equal(idx.sample_cycles, samples["cycle"])
        self.assertEqual(idx.summaries, [summary])
        self.assertEqual(analysis.missing_records(idx, summary), [])

    def test_a_complete_bag_is_plotted(self):
        scripts, samples, summary = synthetic_record(2)
        bag = os.path.join(self.dir, "experiment.bag")
        _write_bag(bag, scripts, samples, summary)
        code, err = self.plot(bag, "--outdir", self.dir)
        self.assertEqual(code, 0, err)
        self.assertNotIn("missing", err)
        self.assertTrue(os.path.isfile(os.path.join(self.dir, "fig4_5_psi3.png")))

    def test_a_truncated_bag_is_refused_naming_what_is_missing(self):
        # the recorder killed after script 2 of 4: scripts 3 and 4 missing, the experiment's summary
        # (written into the bag with the samples) lists them
        scripts, samples, summary = synthetic_record(4)
        bag = os.path.join(self.dir, "experiment.bag")
        _write_bag(bag, scripts[:2], samples, summary)
        self.assertEqual(len(analysis.missing_records(analysis.index_bag(bag), summary)), 2)
        ex = analysis.load(bag)
        self.assertEqual([r.number for r in ex.runs], [1, 2])
        self.assertEqual(len(ex.missing), 2)
        code, err = self.plot(bag, "--outdir", self.dir)
        self.assertEqual(code, 3, err)
        self.assertIn("does not hold everything its summary lists", err)
        for k in (3, 4):
            self.assertIn(f"script {k} (correction, driver script_id {40 + k}): its /planner/script message", err)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "fig4_5_psi3.png")), "a refused bag is not plotted")

    def test_a_bag_without_its_summary_is_checked_against_summary_yaml(self):
        scripts, samples, summary = synthetic_record(3)
        bag = os.path.join(self.dir, "experiment.bag")
        _write_bag(bag, scripts[:1], samples, None)
        with open(os.path.join(self.dir, "summary.yaml"), "w") as f:
            yaml.safe_dump(summary, f)
        code, err = self.plot(bag, "--outdir", self.dir)
        self.assertEqual(code, 3, err)
        self.assertIn("the summary (/experiment/summary)", err)
        self.assertIn("script 2 (correction, driver script_id 42)", err)
        self.assertIn("script 3 (correction, driver script_id 43)", err)


class _Samples:
    """a script view of given samples and velocities (linear interpolation)"""

    def __init__(self, t, q, v):
        self.t, self.q, self.v, self.duration = t, q, v, float(t[-1])

    def eval(self, tt):
        tt = np.atleast_1d(tt)
        p = np.array([np.interp(tt, self.t, x) for x in self.q])
        return p, np.array([np.interp(tt, self.t, x) for x in self.v]), np.zeros_like(p)


class MeasuredArmsModel(unittest.TestCase):
    def test_model_on_measured_arms_reproduces_the_model_on_the_same_path(self):
        # "measured" arms = the planned path sampled at 2500 Hz; "truth" = the body model on the
        # planned script: driving the model with the samples must give the same change of psi3
        from skater_description.model import inertia_coefficients, load_rig
        from skater_planner.friction import BodyModel, FreeJointParams
        from skater_planner.models import default_urdf
        from skater_planner.planner import Planner, PlannerConfig
        from skater_planner.systems import SkaterSystem

        rig = load_rig(default_urdf())
        k = inertia_coefficients(rig, "pinned")
        sysm = SkaterSystem(k, "pinned")
        body = BodyModel(k, rig, FreeJointParams(coulomb_torque=4e-4, static_torque=5e-4, damping=2e-5))
        # the circles' script (the bound was set on it; the max-phase loops' corners are rounded
        # more by MeasuredArms' low-pass: README, Known limits)
        plan = Planner(sysm, PlannerConfig.from_rig(rig, max_velocity=5.0, max_acceleration=60.0)).plan_reorient(
            [3.1, 3.1, 0.2], 0.3, relative=True, method="sinusoid"
        )
        truth = body.simulate(plan.script, 0.2)
        t = np.arange(0.0, plan.script.duration, 4e-4)
        q = plan.script.eval(t)[0].T
        kn = plan.knots(sysm)
        sd = analysis.ScriptData(
            kn["t"],
            kn["pos"],
            kn["vel"],
            kn["psi3"],
            plan.loop_count,
            plan.phase_per_loop,
            "sinusoid",
            plan.target_psi3,
        )
        run = analysis.Run(sd, 10.0 + t, t, np.zeros_like(t), q)
        ex = analysis.Experiment(0.0, {}, {"t": 10.0 + truth.t, "psi3": truth.psi3}, [sd], [run])
        rows = analysis.model_on_measured_arms(ex, body)
        self.assertEqual(len(rows), 1)
        self.assertAlmostEqual(rows[0]["truth"], truth.final_psi3 - 0.2, places=12)
        self.assertLess(abs(rows[0]["model_measured_arms"] - rows[0]["truth"]), 2e-4)
        self.assertGreater(abs(rows[0]["truth"] - 0.3), 1e-3, "friction should move it off the geometric 0.3")
        # "predicted" is the script's final prediction (a friction-aware one is after the body's
        # coast, past the last knot's psi3), read from the message
        from skater_planner.friction import FrictionAwarePlanner
        from skater_planner.ros_msgs import plan_to_msg

        fa = FrictionAwarePlanner(
            Planner(sysm, PlannerConfig.from_rig(rig, max_velocity=5.0, max_acceleration=60.0)), body
        ).plan_reorient([3.1, 3.1, 0.2], 0.3, relative=True)
        sd2 = analysis._script(plan_to_msg(fa, sysm))
        self.assertEqual(sd2.predicted_final, fa.predicted_final_psi3)
        self.assertGreater(abs(sd2.predicted_final - sd2.psi3[-1]), 1e-4, "the body coasts after the script")
        ex.runs[0].script = sd2
        self.assertAlmostEqual(
            analysis.model_on_measured_arms(ex, body)[0]["predicted"], fa.predicted_final_psi3 - 0.2, places=12
        )
        with self.assertRaises(ValueError):
            analysis.MeasuredArms([0.0, 0.0, 1.0], np.zeros((3, 2)))

    def test_pot_noise_does_not_bias_the_model_on_measured_arms(self):
        # a +90 deg script's path sampled at 2500 Hz with the simulated pots' noise (0.6 count
        # rms, then rounded to the 1.45 mrad count): Coulomb friction rectifies the velocity noise
        # of a raw or moving-averaged gradient (10 samples here); the low-passed
        # estimate stays within 2 mrad of the model on the clean path, over five noise draws
        from skater_description.model import inertia_coefficients, load_rig
        from skater_planner.friction import BodyModel, FreeJointParams
        from skater_planner.models import default_urdf
        from skater_planner.planner import Planner, PlannerConfig
        from skater_planner.systems import SkaterSystem

        rig = load_rig(default_urdf())
        k = inertia_coefficients(rig, "pinned")
        body = BodyModel(k, rig, FreeJointParams(coulomb_torque=4e-4, static_torque=5e-4, damping=2e-5))
        plan = Planner(
            SkaterSystem(k, "pinned"), PlannerConfig.from_rig(rig, max_velocity=5.0, max_acceleration=60.0)
        ).plan_reorient([3.1, 3.1, 0.2], math.pi / 2, relative=True, method="sinusoid")  # as above
        t = np.arange(0.0, plan.script.duration, 4e-4)
        q = plan.script.eval(t)[0].T
        clean = body.simulate(analysis.MeasuredArms(t, q), 0.2).final_psi3
        self.assertAlmostEqual(clean, body.simulate(plan.script, 0.2).final_psi3, delta=1e-3)  # the filter's own effect
        import rospkg
        import yaml

        with open(os.path.join(rospkg.RosPack().get_path("skater_driver"), "config", "driver.yaml")) as f:
            count = float(yaml.safe_load(f)["pot"]["gain"])  # the nominal pot map: 1.45e-3 rad per count
        rng = np.random.default_rng(5)
        misses, raw = [], []
        for _ in range(5):
            noisy = np.round((q + rng.normal(0.0, 0.6 * count, q.shape)) / count) * count
            misses.append(body.simulate(analysis.MeasuredArms(t, noisy), 0.2).final_psi3 - clean)
            g = np.gradient(noisy, t, axis=0)  # the naive estimate, for contrast
            g = np.array([np.convolve(x, np.ones(10) / 10, mode="same") for x in g.T])
            raw.append(body.simulate(_Samples(t, noisy.T, g), 0.2).final_psi3 - clean)
        self.assertLess(max(abs(m) for m in misses), 2e-3, misses)
        self.assertGreater(abs(np.mean(raw)), 2 * max(abs(m) for m in misses), "the naive estimate should be biased")
        with self.assertRaises(ValueError):
            analysis.MeasuredArms(t, q, cutoff=0.0)

    def test_identify_friction_recovers_the_coulomb_torque(self):
        from skater_description.model import inertia_coefficients, load_rig
        from skater_planner.friction import BodyModel, FreeJointParams
        from skater_planner.models import default_urdf
        from skater_planner.planner import Planner, PlannerConfig
        from skater_planner.systems import SkaterSystem

        rig = load_rig(default_urdf())
        k = inertia_coefficients(rig, "pinned")
        sysm = SkaterSystem(k, "pinned")
        true = dict(coulomb_torque=4e-4, static_torque=5e-4, damping=2e-5)
        truth_body = BodyModel(k, rig, FreeJointParams(**true))
        pl = Planner(sysm, PlannerConfig.from_rig(rig, max_velocity=5.0, max_acceleration=60.0))
        runs, measured, off = [], [], 0.0
        for start, d in (([3.1, 3.1, 0.2], 1.2), ([3.1, 3.1, 1.4], -0.5)):
            plan = pl.plan_reorient(start, d, relative=True)
            t = np.arange(0.0, plan.script.duration, 4e-4)
            kn = plan.knots(sysm)
            sd = analysis.ScriptData(kn["t"], kn["pos"], kn["vel"], kn["psi3"], 1, 0.0, "sinusoid", 0.0)
            runs.append(analysis.Run(sd, off + t, t, np.full(t.size, start[2]), plan.script.eval(t)[0].T))
            measured.append((start[2], truth_body.simulate(plan.script, start[2]).final_psi3 - start[2]))
            off += 100.0
        ex = analysis.Experiment(0.0, {}, {}, [r.script for r in runs], runs)

        def make(scale):
            return BodyModel(
                k, rig, FreeJointParams(coulomb_torque=8e-4 * scale, static_torque=1e-3 * scale, damping=2e-5)
            )

        fit = analysis.identify_friction(ex, make, measured)
        # 3 % off: the measured-arms filter rounds the planned velocity corners, which
        # moves these scripts by < 0.5 mrad, and psi3 is not very sensitive to the torque
        self.assertAlmostEqual(8e-4 * fit["scale"], 4e-4, delta=0.04 * 4e-4)
        self.assertLess(fit["rms"], 0.2 * fit["rms_prior"])
        with self.assertRaises(ValueError):
            analysis.identify_friction(ex, make, [None, None])


if __name__ == "__main__":
    unittest.main()
