// Each fault detector trips on its cause, latches, and resets only once the cause is gone.
#include <gtest/gtest.h>

#include "skater_driver/faults.h"

using namespace skater_driver;

namespace
{
SafetyInput healthy()
{
  SafetyInput in;
  in.frame_received = true;
  in.sequence_ok = true;
  in.pot_counts = { { 2000, 2100 } };
  in.q = { { 2.0, 3.0 } };
  in.q_d = { { 2.0, 3.0 } };
  in.tracking_active = true;
  return in;
}

SafetyConfig config()
{
  SafetyConfig c;
  c.max_missed_frames = 3;
  c.max_sequence_errors = 2;
  c.tracking_error_max = 0.2;
  c.limit_margin = 0.02;
  c.lower = { { 0.848, 0.848 } };  // this test's stops (SafetyMonitor takes any limits; the numbers in
  c.upper = { { 5.370, 5.370 } };  // the tests below are relative to these, not read from the URDF)
  c.pot_counts = { { { 100, 4000 }, { 100, 4000 } } };
  return c;
}

// Runs `bad` cycles with the cause then checks latch + failed reset + successful reset after.
void checkLatchAndReset(SafetyMonitor& m, const SafetyInput& bad, uint32_t bit)
{
  EXPECT_EQ(m.update(bad) & bit, bit) << faultName(bit);
  EXPECT_FALSE(m.reset() && (bit != fault::kEstop)) << faultName(bit) << " reset while the cause persists";
  if (bit != fault::kEstop)
    EXPECT_EQ(m.latched() & bit, bit);
  // cause gone, but still latched until reset
  m.update(healthy());
  m.update(healthy());
  EXPECT_EQ(m.latched() & bit, bit) << faultName(bit) << " must latch";
  EXPECT_TRUE(m.reset());
  EXPECT_EQ(m.latched(), 0u);
  EXPECT_EQ(m.update(healthy()), 0u);
}
}  // namespace

TEST(Faults, HealthyRunsClean)
{
  SafetyMonitor m(config());
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(m.update(healthy()), 0u);
}

TEST(Faults, MissingFramesAfterMoreThanN)
{
  SafetyMonitor m(config());
  m.update(healthy());
  SafetyInput none = healthy();
  none.frame_received = false;
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(m.update(none), 0u) << "cycle " << i;  // N = 3 tolerated
  checkLatchAndReset(m, none, fault::kMissingFrames);
  // an intermittent loss never accumulates past N
  for (int i = 0; i < 50; ++i)
    EXPECT_EQ(m.update(i % 2 ? none : healthy()), 0u);
}

TEST(Faults, SequenceMismatchBeyondBound)
{
  SafetyMonitor m(config());
  SafetyInput bad = healthy();
  bad.sequence_ok = false;
  EXPECT_EQ(m.update(bad), 0u);
  EXPECT_EQ(m.update(bad), 0u);
  checkLatchAndReset(m, bad, fault::kSequence);
}

TEST(Faults, PotOutOfCalibratedRange)
{
  SafetyMonitor m(config());
  SafetyInput bad = healthy();
  bad.pot_counts[1] = 4095;  // wire break: rail
  checkLatchAndReset(m, bad, fault::kPotRange);
  bad = healthy();
  bad.pot_counts[0] = 50;
  checkLatchAndReset(m, bad, fault::kPotRange);
}

TEST(Faults, TrackingError)
{
  SafetyMonitor m(config());
  SafetyInput bad = healthy();
  bad.q[0] = 2.25;
  checkLatchAndReset(m, bad, fault::kTracking);
  bad.tracking_active = false;  // idle (motors off): no tracking check
  EXPECT_EQ(m.update(bad), 0u);
}

TEST(Faults, CommandedAngleBeyondLimitMinusMargin)
{
  SafetyMonitor m(config());
  SafetyInput bad = healthy();
  bad.q_d[1] = 5.36;  // upper 5.370 - margin 0.02 = 5.350
  bad.q[1] = 5.34;
  checkLatchAndReset(m, bad, fault::kCommandLimit);
}

TEST(Faults, MeasuredAngleBeyondLimitMinusMargin)
{
  SafetyMonitor m(config());
  m.update(healthy());  // arms the check (inside the band)
  SafetyInput bad = healthy();
  bad.q[0] = 0.86;  // lower 0.848 + 0.02 = 0.868
  bad.q_d[0] = 0.87;
  EXPECT_EQ(m.update(bad) & fault::kMeasuredLimit, fault::kMeasuredLimit);
  // the arm resting there can be reset (so it can be driven back in) ...
  EXPECT_TRUE(m.reset());
  EXPECT_EQ(m.update(bad) & fault::kMeasuredLimit, 0u);
  // ... and the check re-arms once it is back inside
  m.update(healthy());
  EXPECT_EQ(m.update(bad) & fault::kMeasuredLimit, fault::kMeasuredLimit);
  // not checked while calibrating (the arm goes to the stop on purpose)
  SafetyMonitor c(config());
  SafetyInput cal = bad;
  cal.limits_active = false;
  cal.tracking_active = false;
  c.update(healthy());
  EXPECT_EQ(c.update(cal), 0u);
}

TEST(Faults, BoxFaultBusOffEstop)
{
  SafetyMonitor m(config());
  SafetyInput bad = healthy();
  bad.box_fault = true;
  checkLatchAndReset(m, bad, fault::kBoxFault);
  bad = healthy();
  bad.bus_off = true;
  checkLatchAndReset(m, bad, fault::kBusOff);
  bad = healthy();
  bad.estop_request = true;
  EXPECT_EQ(m.update(bad), fault::kEstop);
  EXPECT_EQ(m.firstFault(), fault::kEstop);
  for (int i = 0; i < 10; ++i)
    EXPECT_EQ(m.update(healthy()), fault::kEstop);  // latched
  EXPECT_TRUE(m.reset());
  EXPECT_EQ(m.update(healthy()), 0u);
}

TEST(Faults, Names)
{
  EXPECT_EQ(faultNames(0), "none");
  EXPECT_EQ(faultNames(fault::kEstop | fault::kTracking), "tracking_error,estop");
  for (uint32_t i = 0; i < fault::kCount; ++i)
    EXPECT_STRNE(faultName(1U << i), "");
}

TEST(Faults, CommandedLimitAllowanceForAMoveAwayFromAStop)
{
  SafetyMonitor m(config());
  SafetyInput in = healthy();
  in.q = { { 0.85, 3.0 } };  // resting at the lower stop
  in.q_d = { { 0.85, 3.0 } };
  EXPECT_EQ(m.update(in) & fault::kCommandLimit, fault::kCommandLimit);  // no allowance: latches
  EXPECT_FALSE(m.reset());                                               // the cause is still there
  SafetyMonitor m2(config());
  in.allow_lo = { { 0.85, 1e300 } };
  EXPECT_EQ(m2.update(in), 0u);  // as far out as it started: allowed
  in.q_d[0] = 0.849;             // further out: not allowed
  EXPECT_EQ(m2.update(in) & fault::kCommandLimit, fault::kCommandLimit);
}

TEST(Faults, MeasuredLimitHysteresis)
{
  SafetyMonitor m(config());
  SafetyInput in = healthy();
  in.q[0] = 0.848 + 0.02 + 0.01;  // inside the band but not well inside: not armed yet
  in.q_d[0] = in.q[0];
  EXPECT_EQ(m.update(in), 0u);
  in.q[0] = 0.86;  // out of the band: not armed, no fault (an arm leaving a stop)
  EXPECT_EQ(m.update(in), 0u);
  in.q[0] = 0.848 + 0.045;  // well inside: armed
  in.q_d[0] = in.q[0];
  EXPECT_EQ(m.update(in), 0u);
  in.q[0] = 0.875;  // still inside the band: fine
  EXPECT_EQ(m.update(in), 0u);
  in.q[0] = 0.865;  // out: fault
  EXPECT_EQ(m.update(in) & fault::kMeasuredLimit, fault::kMeasuredLimit);
}

TEST(Faults, MeasuredLimitDisarmsWhileIdle)
{
  SafetyMonitor m(config());
  SafetyInput in = healthy();
  m.update(in);  // armed at 2.0 rad
  in.tracking_active = false;
  in.q[0] = 0.86;  // drifted to the stop with the motors off
  EXPECT_EQ(m.update(in), 0u);
  in.tracking_active = true;  // a move away from the stop starts: not armed there
  in.q_d[0] = 0.86;
  in.allow_lo = { { 0.86, 1e300 } };
  EXPECT_EQ(m.update(in), 0u);
}

TEST(Faults, EveryFaultIsExplainedWithHowToClearIt)
{
  for (uint32_t i = 0; i < fault::kCount; ++i)
  {
    const uint32_t b = 1U << i;
    EXPECT_STRNE(faultName(b), "") << "bit " << i;
    EXPECT_GT(std::string(faultMeaning(b)).size(), 20u) << faultName(b);
  }
  EXPECT_STREQ(faultMeaning(1U << fault::kCount), "");
  const std::string a = faultAdvice(fault::kMissingFrames | fault::kBoxFault);
  EXPECT_EQ(a.find("missing_frames: "), 0u) << a;
  EXPECT_NE(a.find("; box_fault: "), std::string::npos) << a;
  EXPECT_NE(a.find("SCHED_FIFO"), std::string::npos) << a;
  EXPECT_EQ(a.substr(a.size() - std::string(kClearFault).size()), kClearFault) << a;
  EXPECT_NE(std::string(kClearFault).find("/skater_driver/reset"), std::string::npos);
}
