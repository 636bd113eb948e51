// The fault-clearing handshake (reset_handshake.h) and the commanded-limit allowance (faults.h)
// with a SafetyMonitor fed by hand: start-up clearing for exactly clear_fault_cycles (the box's
// report not believed meanwhile), a reset answered as soon as the cause is gone, a reset refused
// naming the causes when they outlast the clearing, no clear_fault while enabled or e-stopping.
#include "skater_driver/reset_handshake.h"

#include <gtest/gtest.h>

using namespace skater_driver;

namespace
{
SafetyInput healthy()
{
  SafetyInput in;
  in.frame_received = true;
  in.q = { { 2.0, 3.0 } };
  in.q_d = in.q;
  in.pot_counts = { { 1000, 2000 } };
  return in;
}
}  // namespace

TEST(ResetHandshake, StartUpClearsTheBoxForExactlyTheClearingCycles)
{
  ResetHandshake h(5);
  for (int k = 0; k < 5; ++k)
  {
    EXPECT_FALSE(h.trustBox()) << k;
    EXPECT_TRUE(h.clearing());
    EXPECT_TRUE(h.clearFaultBit(false, false)) << k;
  }
  EXPECT_TRUE(h.trustBox());
  EXPECT_FALSE(h.clearing());
  EXPECT_FALSE(h.clearFaultBit(false, false));
  h.clearBox();  // a reset with nothing latched
  EXPECT_FALSE(h.trustBox());
  EXPECT_FALSE(h.clearFaultBit(true, false)) << "never with the motors enabled";
  EXPECT_FALSE(h.clearFaultBit(false, true)) << "never with an e-stop";
  EXPECT_TRUE(h.clearFaultBit(false, false));
  SafetyMonitor s;
  EXPECT_EQ(h.settle(false, s), ResetHandshake::Outcome::kNone) << "nothing pending";
}

TEST(ResetHandshake, AcceptedAsSoonAsTheCauseIsGone)
{
  SafetyMonitor s;
  ResetHandshake h(10);
  for (int k = 0; k < 10; ++k)
    h.clearFaultBit(false, false);
  SafetyInput in = healthy();
  in.bus_off = true;
  s.update(in);
  ASSERT_EQ(s.latched(), fault::kBusOff);
  h.request(42);
  EXPECT_TRUE(h.pending());
  for (int k = 0; k < 3; ++k)
  {
    s.update(in);  // the cause is still there
    EXPECT_EQ(h.settle(false, s), ResetHandshake::Outcome::kNone);
    h.clearFaultBit(false, false);
  }
  in.bus_off = false;
  s.update(in);
  EXPECT_EQ(h.settle(true, s), ResetHandshake::Outcome::kNone) << "the box still reports a fault";
  h.clearFaultBit(false, false);
  s.update(in);
  EXPECT_EQ(h.settle(false, s), ResetHandshake::Outcome::kAccepted);
  EXPECT_EQ(h.id(), 42u);
  EXPECT_EQ(s.latched(), 0u);
  EXPECT_FALSE(h.pending());
}

TEST(ResetHandshake, RejectedNamingTheCausesWhenTheyOutlastTheClearing)
{
  SafetyConfig c;
  c.pot_counts = { { { { 0.5, 4094.5 } }, { { 0.5, 4094.5 } } } };  // as the controller sets them
  SafetyMonitor s(c);
  ResetHandshake h(4);
  for (int k = 0; k < 4; ++k)
    h.clearFaultBit(false, false);
  SafetyInput in = healthy();
  in.pot_counts[1] = 0;  // a wire break
  s.update(in);
  ASSERT_TRUE(s.latched() & fault::kPotRange);
  h.request(7);
  int cycles = 0;
  ResetHandshake::Outcome o = ResetHandshake::Outcome::kNone;
  while (o == ResetHandshake::Outcome::kNone && cycles < 100)
  {
    s.update(in);
    o = h.settle(true, s);
    h.clearFaultBit(false, false);
    ++cycles;
  }
  EXPECT_EQ(o, ResetHandshake::Outcome::kRejected);
  EXPECT_EQ(cycles, 5) << "the 4 clearing cycles, then the answer";
  EXPECT_EQ(h.causes(), fault::kPotRange | fault::kBoxFault);
  EXPECT_NE(s.latched(), 0u);
}

TEST(LimitAllowance, StartsWhereTheArmIsAndShrinksToTheBandForGood)
{
  LimitAllowance a;
  EXPECT_GT(a.lo()[0], 1e299) << "by default the band itself";
  const std::array<double, 2> lo{ { 0.868, 0.868 } }, hi{ { 5.35, 5.35 } };
  a.allowFrom({ { 0.85, 5.36 } });  // resting on the lower stop of arm 1, the upper of arm 2
  a.update({ { 0.86, 5.355 } }, lo, hi);
  EXPECT_EQ(a.lo()[0], 0.85);
  EXPECT_EQ(a.hi()[1], 5.36);
  a.update({ { 0.9, 5.355 } }, lo, hi);  // arm 1's reference inside: its allowance is gone
  EXPECT_GT(a.lo()[0], 1e299);
  EXPECT_EQ(a.hi()[1], 5.36);
  a.update({ { 0.85, 5.3 } }, lo, hi);
  EXPECT_GT(a.lo()[0], 1e299) << "and does not come back";
  EXPECT_LT(a.hi()[1], -1e299);
}
