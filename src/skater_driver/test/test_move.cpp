// The minimum-jerk move (move.h): the profile's derivatives against finite differences of its
// position, its peak factors against a dense search, the reference's ends, and checkMove: the
// band is the scripts' position_margin (not the fault band's limit_margin), the peak velocity and
// acceleration limits, bad durations and targets, the message naming joint, value and limit.
#include "skater_driver/move.h"

#include "script_limits_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace skater_driver;

namespace
{
ScriptLimits limits()
{
  return test::scriptLimits();
}
}  // namespace

TEST(MinJerk, DerivativesAreThoseOfThePosition)
{
  // central differences: truncation h^2/6 max|s'''| = h^2/6 * 60 (s''' = 60 (1 - 6x + 6x^2),
  // |.| <= 60) and h^2/12 max|s''''| = h^2/12 * 360 for the second difference; rounding (|s| <= 1)
  // eps/h and 4 eps/h^2
  const double h = 1e-4, eps = std::numeric_limits<double>::epsilon();
  for (double x = 0.01; x < 1.0; x += 0.0137)
  {
    const double d1 = (MinJerk::position(x + h) - MinJerk::position(x - h)) / (2 * h);
    const double d2 = (MinJerk::position(x + h) - 2 * MinJerk::position(x) + MinJerk::position(x - h)) / (h * h);
    EXPECT_NEAR(MinJerk::velocity(x), d1, h * h / 6 * 60 + eps / h) << "x = " << x;
    EXPECT_NEAR(MinJerk::acceleration(x), d2, h * h / 12 * 360 + 4 * eps / (h * h)) << "x = " << x;
  }
  EXPECT_EQ(MinJerk::position(0.0), 0.0);
  EXPECT_DOUBLE_EQ(MinJerk::position(1.0), 1.0);
  for (double x : { 0.0, 1.0 })
  {
    EXPECT_NEAR(MinJerk::velocity(x), 0.0, 1e-15);
    EXPECT_NEAR(MinJerk::acceleration(x), 0.0, 1e-13);
  }
}

TEST(MinJerk, PeakFactorsAreTheMaximaOfTheProfile)
{
  // a dense search misses a smooth maximum by at most max|f''| h^2 / 8
  const double h = 1e-5;
  double vmax = 0, amax = 0;
  for (double x = 0; x <= 1.0; x += h)
  {
    vmax = std::max(vmax, MinJerk::velocity(x));
    amax = std::max(amax, std::abs(MinJerk::acceleration(x)));
  }
  EXPECT_NEAR(vmax, MinJerk::kPeakVelocity, 60 * h * h / 8 + 1e-12);
  EXPECT_LE(vmax, MinJerk::kPeakVelocity + 1e-12);
  EXPECT_NEAR(amax, MinJerk::peakAcceleration(), 360 * h * h / 8 + 1e-12);
  EXPECT_LE(amax, MinJerk::peakAcceleration() + 1e-12);
}

TEST(MoveReference, StartsAtRestEndsAtTheTargetAtRest)
{
  MoveReference m;
  m.start({ { 2.0, 3.0 } }, { { 2.6, 2.5 } }, 10.0, 2.0);
  Reference r;
  EXPECT_FALSE(m.evaluate(10.0, r));
  EXPECT_DOUBLE_EQ(r.q[0], 2.0);
  EXPECT_DOUBLE_EQ(r.q[1], 3.0);
  EXPECT_EQ(r.qd[0], 0.0);
  EXPECT_FALSE(m.evaluate(11.0, r));  // half way: half the distance at the peak velocity
  EXPECT_NEAR(r.q[0], 2.3, 1e-12);
  EXPECT_NEAR(r.q[1], 2.75, 1e-12);
  EXPECT_NEAR(r.qd[0], MinJerk::kPeakVelocity * 0.6 / 2.0, 1e-12);
  EXPECT_NEAR(r.qd[1], -MinJerk::kPeakVelocity * 0.5 / 2.0, 1e-12);
  EXPECT_FALSE(m.evaluate(11.999, r));
  EXPECT_TRUE(m.evaluate(12.0, r));
  EXPECT_EQ(r.q[0], 2.6);
  EXPECT_EQ(r.q[1], 2.5);
  EXPECT_EQ(r.qd[0], 0.0);
  EXPECT_EQ(r.qdd[1], 0.0);
  EXPECT_TRUE(m.evaluate(100.0, r));
  EXPECT_EQ(r.q[0], 2.6);
  // the velocity is the time derivative of the position, the acceleration that of the velocity
  // (central differences: truncation h^2/6 d max|s'''| / T^3 and d max|s''''| / T^4 with
  // max|s'''| = 60, max|s''''| = 360; rounding 2 eps |q| / h)
  const double h = 1e-5, eps = std::numeric_limits<double>::epsilon(), d = 0.6, T = 2.0;
  Reference a, b;
  m.evaluate(10.7 - h, a);
  m.evaluate(10.7 + h, b);
  m.evaluate(10.7, r);
  EXPECT_NEAR(r.qd[0], (b.q[0] - a.q[0]) / (2 * h), h * h / 6 * d * 60 / std::pow(T, 3) + 2 * eps * 2.6 / h);
  EXPECT_NEAR(r.qdd[0], (b.qd[0] - a.qd[0]) / (2 * h), h * h / 6 * d * 360 / std::pow(T, 4) + 2 * eps * 1.0 / h);
}

TEST(CheckMove, TheBandIsThePositionMarginNotTheFaultBand)
{
  const ScriptLimits L = limits();
  const std::array<double, 2> from{ { 2.0, 2.0 } };
  // safety/limit_margin is 0.02 by default: a target 0.03 rad inside the stop is inside the fault
  // band but outside the scripts' band, and refused
  MoveCheck c = checkMove(L, from, { { 0.848 + 0.03, 2.0 } }, 2.0);
  EXPECT_EQ(c.code, MoveCheck::kOutsideBand);
  EXPECT_EQ(c.joint, 0);
  EXPECT_DOUBLE_EQ(c.lo, 0.898);
  EXPECT_DOUBLE_EQ(c.hi, 5.320);
  EXPECT_TRUE(checkMove(L, from, { { 0.898, 5.320 } }, 2.0).ok());
  c = checkMove(L, from, { { 2.0, 5.3201 } }, 2.0);
  EXPECT_EQ(c.code, MoveCheck::kOutsideBand);
  EXPECT_EQ(c.joint, 1);
  EXPECT_EQ(checkMove(L, from, { { std::nan(""), 2.0 } }, 2.0).code, MoveCheck::kOutsideBand);
  for (double T : { 0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity() })
    EXPECT_EQ(checkMove(L, from, { { 2.5, 2.5 } }, T).code, MoveCheck::kBadDuration) << T;
  const std::string m = describe(checkMove(L, from, { { 2.0, 5.35 } }, 2.0), L, 2.0);
  EXPECT_NE(m.find("arm2_joint"), std::string::npos) << m;
  EXPECT_NE(m.find("5.35"), std::string::npos) << m;
  EXPECT_NE(m.find("5.3200"), std::string::npos) << m;
  EXPECT_NE(m.find("position_margin"), std::string::npos) << m;
}

TEST(CheckMove, PeakVelocityAndAccelerationWithinTheScriptLimits)
{
  ScriptLimits L = limits();
  const std::array<double, 2> from{ { 2.0, 3.0 } };
  // velocity-bound: d = 2 rad in T: peak 15/8 d / T = 6 rad/s at T = 0.625 s (acc 10/sqrt3 d/T^2 = 29.6)
  EXPECT_TRUE(checkMove(L, from, { { 4.0, 3.0 } }, 0.6251).ok());
  MoveCheck c = checkMove(L, from, { { 4.0, 3.0 } }, 0.6249);
  EXPECT_EQ(c.code, MoveCheck::kTooFast);
  EXPECT_EQ(c.joint, 0);
  EXPECT_NEAR(c.distance, 2.0, 1e-12);
  EXPECT_NEAR(c.peak_velocity, 15.0 / 8.0 * 2.0 / 0.6249, 1e-12);
  // acceleration-bound: arm 2 by 0.5 rad, limit 60: T^2 = 10/sqrt3 * 0.5 / 60
  const double T = std::sqrt(10.0 / std::sqrt(3.0) * 0.5 / 60.0);
  EXPECT_TRUE(checkMove(L, from, { { 2.0, 2.5 } }, T * 1.0001).ok());
  c = checkMove(L, from, { { 2.0, 2.5 } }, T * 0.9999);
  EXPECT_EQ(c.code, MoveCheck::kTooFast);
  EXPECT_EQ(c.joint, 1);
  EXPECT_NEAR(c.peak_acceleration, 60.0 / (0.9999 * 0.9999), 1e-9);
  const std::string m = describe(c, L, T * 0.9999);
  EXPECT_NE(m.find("arm2_joint"), std::string::npos) << m;
  EXPECT_NE(m.find("limit 60.000"), std::string::npos) << m;
  // distance counts from `from`, not from zero
  EXPECT_TRUE(checkMove(L, { { 4.0, 3.0 } }, { { 4.0, 3.0 } }, 0.01).ok());
}
