// The quiet hold (quiet_hold.h) fed by hand: an arm goes quiet after exactly settle_cycles inside
// quiet_band at under quiet_velocity, not before; stays quiet up to wake_band (hysteresis) and
// wakes beyond it; never while not holding or with quiet_band = 0; a quiet arm's torque is the PD
// J (k e - c v), clipped, without feed-forward; an awake arm's command is the law's, untouched.
#include "skater_driver/quiet_hold.h"

#include <gtest/gtest.h>

using namespace skater_driver;

namespace
{
struct Arms
{
  HoldParams p;
  QuietHold q{ p };
  Reference r;
  std::array<double, 2> q_lp{ { 2.0, 3.0 } }, v{ { 0, 0 } }, J{ { 4e-3, 5e-3 } }, tau_max{ { 0.6, 0.6 } };
  std::array<SlidingModeOutput, 2> out;
  explicit Arms(const HoldParams& hp = HoldParams()) : p(hp), q(hp)
  {
    r.q = { { 2.0, 3.0 } };
  }
  void cycle(bool holding = true)
  {
    for (auto& o : out)
    {
      o = SlidingModeOutput();
      o.tau_eq = 0.1;  // the law's command, to be replaced when quiet
      o.tau = 0.25;
    }
    q.apply(holding, r, q_lp, v, J, tau_max, out);
  }
};
}  // namespace

TEST(QuietHold, QuietAfterExactlySettleCyclesInsideTheBand)
{
  Arms a;
  a.q_lp[0] = 2.0 + 0.5 * a.p.quiet_band;
  a.q_lp[1] = 3.0 + 1.5 * a.p.quiet_band;  // outside the quiet band: stays awake
  for (int k = 1; k < a.p.settle_cycles; ++k)
  {
    a.cycle();
    ASSERT_FALSE(a.q.quiet(0)) << "cycle " << k;
    EXPECT_EQ(a.out[0].tau, 0.25);
  }
  a.cycle();
  EXPECT_TRUE(a.q.quiet(0));
  EXPECT_FALSE(a.q.quiet(1));
  EXPECT_EQ(a.out[1].tau, 0.25) << "the awake arm keeps the law's command";
  EXPECT_EQ(a.out[1].tau_eq, 0.1);
  // the PD on the low-passed angle and the slow velocity, no feed-forward
  EXPECT_EQ(a.out[0].tau_eq, 0.0);
  EXPECT_DOUBLE_EQ(a.out[0].tau, 4e-3 * (a.p.stiffness * (2.0 - a.q_lp[0]) - a.p.damping * 0.0));
}

TEST(QuietHold, TooFastRestartsTheCount)
{
  Arms a;
  for (int k = 0; k < a.p.settle_cycles - 1; ++k)
    a.cycle();
  a.v[0] = 2 * a.p.quiet_velocity;
  a.cycle();
  a.v[0] = 0.0;
  for (int k = 1; k < a.p.settle_cycles; ++k)
    a.cycle();
  EXPECT_FALSE(a.q.quiet(0)) << "the count restarted at the fast cycle";
  EXPECT_TRUE(a.q.quiet(1));
  a.cycle();
  EXPECT_TRUE(a.q.quiet(0));
}

TEST(QuietHold, HysteresisThenWakesBeyondTheWakeBand)
{
  Arms a;
  for (int k = 0; k < a.p.settle_cycles; ++k)
    a.cycle();
  ASSERT_TRUE(a.q.quiet(0));
  a.q_lp[0] = 2.0 - 0.99 * a.p.wake_band;  // beyond the quiet band, inside the wake band
  a.v[0] = 0.05;
  a.cycle();
  EXPECT_TRUE(a.q.quiet(0));
  EXPECT_DOUBLE_EQ(a.out[0].tau, 4e-3 * (a.p.stiffness * (a.r.q[0] - a.q_lp[0]) - a.p.damping * 0.05));
  a.q_lp[0] = 2.0 - 1.01 * a.p.wake_band;
  a.cycle();
  EXPECT_FALSE(a.q.quiet(0));
  EXPECT_EQ(a.out[0].tau, 0.25);
  EXPECT_TRUE(a.q.quiet(1));
}

TEST(QuietHold, PdIsClippedToTauMax)
{
  HoldParams hp;
  hp.settle_cycles = 1;
  Arms a(hp);
  a.cycle();
  ASSERT_TRUE(a.q.quiet(0));
  a.tau_max[0] = 1e-5;
  a.q_lp[0] = 2.0 + 0.9 * hp.wake_band;
  a.cycle();
  EXPECT_EQ(a.out[0].tau, -1e-5);
  EXPECT_LT(a.out[0].tau_fb, -1e-5);
}

TEST(QuietHold, NeverWhileNotHoldingOrWhenOff)
{
  Arms a;
  for (int k = 0; k < 3 * a.p.settle_cycles; ++k)
    a.cycle(false);
  EXPECT_FALSE(a.q.quiet(0) || a.q.quiet(1));
  for (int k = 0; k < a.p.settle_cycles; ++k)
    a.cycle();
  ASSERT_TRUE(a.q.quiet(0));
  a.cycle(false);  // a move: both wake at once
  EXPECT_FALSE(a.q.quiet(0) || a.q.quiet(1));
  for (int k = 0; k < a.p.settle_cycles; ++k)
    a.cycle();
  a.q.wake();
  EXPECT_FALSE(a.q.quiet(0) || a.q.quiet(1));
  HoldParams off;
  off.quiet_band = 0.0;
  Arms b(off);
  b.q_lp = b.r.q;
  for (int k = 0; k < 3 * b.p.settle_cycles; ++k)
    b.cycle();
  EXPECT_FALSE(b.q.quiet(0) || b.q.quiet(1));
}
