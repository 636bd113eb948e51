// The script's progress (progress.h) from records made by hand: the state through load, start,
// run, done and abort; the RMS and maximum tracking error against a direct computation over the
// running records only (restarted by the next run); fraction and psi3 at the start and now. (The
// state numbers are skater_msgs/ScriptProgress's: the node static_asserts them.)
#include "skater_driver/progress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace skater_driver;

namespace
{
CycleRecord rec(double script_time, double e0, double e1, double psi3)
{
  CycleRecord r;
  r.script_time = script_time;
  r.e = { { e0, e1 } };
  r.psi3 = psi3;
  return r;
}
}  // namespace

TEST(ProgressTracker, StatesOfARun)
{
  ProgressTracker p;
  EXPECT_EQ(p.state(), ProgressReport::kNone);
  EXPECT_FALSE(p.abort("aborted")) << "nothing to abort";
  p.loaded(7, 2.0);
  ProgressReport r = p.snapshot();
  EXPECT_EQ(r.state, ProgressReport::kLoaded);
  EXPECT_EQ(r.script_id, 7u);
  EXPECT_EQ(r.duration, 2.0);
  EXPECT_FALSE(p.abort("aborted")) << "loaded, not running";
  p.starting(true);
  EXPECT_EQ(p.snapshot().state, ProgressReport::kWaiting);
  EXPECT_EQ(p.snapshot().message, "waiting for the start time");
  p.add(rec(-1.0, 0.5, 0.5, 1.0));  // before the start: not counted
  EXPECT_EQ(p.state(), ProgressReport::kWaiting);
  p.add(rec(0.0, 0.01, 0.0, 1.25));
  p.add(rec(0.5, 0.03, 0.0, 1.5));
  r = p.snapshot();
  EXPECT_EQ(r.state, ProgressReport::kRunning);
  EXPECT_EQ(r.psi3_start, 1.25);
  EXPECT_EQ(r.psi3, 1.5);
  EXPECT_EQ(r.elapsed, 0.5);
  EXPECT_DOUBLE_EQ(r.fraction, 0.25);
  p.done();
  r = p.snapshot();
  EXPECT_EQ(r.state, ProgressReport::kDone);
  EXPECT_EQ(r.fraction, 1.0);
  EXPECT_FALSE(p.abort("fault")) << "done is done";
  p.add(rec(-1.0, 0.9, 0.9, 1.75));
  r = p.snapshot();
  EXPECT_EQ(r.max_error[0], 0.03) << "records after the run do not count";
  EXPECT_EQ(r.psi3, 1.75);
  // a second run: loaded, started, aborted while running
  p.loaded(8, 1.0);
  p.starting(false);
  EXPECT_EQ(p.snapshot().message, "starting");
  p.add(rec(0.0, 0.02, 0.01, 0.0));
  EXPECT_TRUE(p.abort("fault: estop"));
  r = p.snapshot();
  EXPECT_EQ(r.state, ProgressReport::kAborted);
  EXPECT_EQ(r.message, "fault: estop");
  EXPECT_EQ(r.max_error[0], 0.02) << "restarted with the run (the first one's was 0.03)";
  EXPECT_EQ(r.rms_error[1], 0.01);
  p.refused("script rejected: knot 3");
  EXPECT_EQ(p.snapshot().state, ProgressReport::kNone);
  EXPECT_EQ(p.snapshot().message, "script rejected: knot 3");
  EXPECT_STREQ(progressStateName(ProgressReport::kAborted), "aborted");
}

TEST(ProgressTracker, RmsAndMaxErrorOverTheRunningRecords)
{
  ProgressTracker p;
  p.loaded(1, 3.0);
  p.starting(false);
  std::mt19937 rng(5);
  std::normal_distribution<double> e(0.0, 0.004);
  double sq[2] = { 0, 0 }, mx[2] = { 0, 0 };
  int n = 0;
  for (int k = 0; k < 7500; ++k)
  {
    const double e0 = e(rng), e1 = 0.5 * e(rng) + 0.001;
    const bool running = k >= 100 && k < 7000;
    p.add(rec(running ? (k - 100) * 4e-4 : -1.0, e0, e1, 0.0));
    if (!running)
      continue;
    ++n;
    sq[0] += e0 * e0;
    sq[1] += e1 * e1;
    mx[0] = std::max(mx[0], std::abs(e0));
    mx[1] = std::max(mx[1], std::abs(e1));
  }
  const ProgressReport r = p.snapshot();
  for (int j = 0; j < 2; ++j)
  {
    EXPECT_NEAR(r.rms_error[j], std::sqrt(sq[j] / n), 1e-15) << j;
    EXPECT_EQ(r.max_error[j], mx[j]) << j;
  }
  EXPECT_DOUBLE_EQ(r.elapsed, 6899 * 4e-4);
  EXPECT_NEAR(r.fraction, 6899 * 4e-4 / 3.0, 1e-15);
}

TEST(ProgressTracker, AScriptLoadedWhileAnotherRunsStartsItsStatisticsWithItsOwnRun)
{
  ProgressTracker p;
  p.loaded(1, 1.0);
  p.starting(false);
  p.add(rec(0.0, 0.3, 0.3, 0.0));
  p.loaded(2, 1.0);  // validated while script 1 still runs
  p.add(rec(0.1, 0.4, 0.4, 0.0));
  p.add(rec(-1.0, 0.0, 0.0, 0.0));  // script 1 ended
  p.starting(false);
  p.add(rec(0.0, 0.01, 0.02, 0.5));
  const ProgressReport r = p.snapshot();
  EXPECT_EQ(r.script_id, 2u);
  EXPECT_EQ(r.max_error[0], 0.01);
  EXPECT_EQ(r.rms_error[1], 0.02);
  EXPECT_EQ(r.psi3_start, 0.5);
}

TEST(ProgressTracker, RunOutcomeOfOneScript)
{
  // the FollowScript action's view: its own script pending, done or aborted; any other = replaced
  ProgressTracker p;
  p.loaded(3, 1.0);
  EXPECT_EQ(runOutcome(3, p.snapshot()), RunOutcome::kReplaced) << "loaded but not started: not this run";
  p.starting(false);
  EXPECT_EQ(runOutcome(3, p.snapshot()), RunOutcome::kPending);
  p.add(rec(0.0, 0.0, 0.0, 0.0));
  EXPECT_EQ(runOutcome(3, p.snapshot()), RunOutcome::kPending);
  EXPECT_EQ(runOutcome(2, p.snapshot()), RunOutcome::kReplaced);
  p.done();
  EXPECT_EQ(runOutcome(3, p.snapshot()), RunOutcome::kSucceeded);
  p.loaded(4, 1.0);
  EXPECT_EQ(runOutcome(3, p.snapshot()), RunOutcome::kReplaced);
  p.starting(true);
  EXPECT_TRUE(p.abort("fault: estop"));
  EXPECT_EQ(runOutcome(4, p.snapshot()), RunOutcome::kAborted);
  p.loaded(5, 1.0);
  p.starting(false);
  p.refused("script rejected: knot 2");
  EXPECT_EQ(runOutcome(5, p.snapshot()), RunOutcome::kReplaced) << "a later script was refused: its report";
}
