// SensorChecks against closed forms: the stuck detector fires when a constant torque would have
// carried a free arm stuck_counts counts (T = sqrt(2 N c J / tau)), never for a healthy arm that
// moves as that torque says (also when it reverses), and the jump check's bound.
#include <gtest/gtest.h>

#include "skater_driver/sensor_checks.h"

#include <cmath>

using namespace skater_driver;

namespace
{
constexpr double kC = 5.93 / 4095;  // rad per count
constexpr double kJ = 4e-3;         // kg m^2
constexpr double kDt = 4e-4;        // s
}  // namespace

TEST(SensorChecks, StuckAfterTheDerivedTimeUnderConstantTorque)
{
  SensorChecks sc;
  const double tau = 0.5, n = sc.params().stuck_counts;
  const double t_expected = std::sqrt(2.0 * n * kC * kJ / tau);
  int k = 0;
  while (!sc.stuck(0, 2000.0, kC, kDt, tau, 0.0, kJ) && k < 100000)
    ++k;
  const double t = k * kDt;
  EXPECT_NEAR(t, t_expected, 2 * kDt) << "closed form sqrt(2 N c J / tau) = " << t_expected;
}

TEST(SensorChecks, AHealthyArmUnderTorqueIsNeverStuck)
{
  // the reading follows x(t) = v0 t + tau t^2 / (2 J), also through a reversal at the anchor
  for (double v0 : { 0.0, -0.03, 0.03 })
  {
    SensorChecks sc;
    const double tau = 5e-4;  // 0.125 rad/s^2: at rest (< 0.05 rad/s) for 0.4-0.64 s, ~7 counts
    double x = 0.0, v = v0;
    for (int k = 0; k < 5000; ++k)
    {
      const double counts = 2000.0 + std::round(x / kC);
      ASSERT_FALSE(sc.stuck(0, counts, kC, kDt, tau, v, kJ)) << "v0 " << v0 << " cycle " << k;
      v += tau / kJ * kDt;
      x += v * kDt;
      if (std::abs(v) > sc.params().rest_velocity)
        break;  // moving: no longer judged
    }
  }
}

TEST(SensorChecks, NoTorqueNoVerdictAndFrictionFloor)
{
  SensorCheckParams p;
  p.stuck_torque_floor = 0.1;
  SensorChecks sc(p);
  for (int k = 0; k < 100000; ++k)
    ASSERT_FALSE(sc.stuck(1, 1500.0, kC, kDt, 0.09, 0.0, kJ)) << k;
}

TEST(SensorChecks, JumpBeyondVelocityAccelerationAndSlack)
{
  SensorChecks sc;
  const double v = 2.0;                                   // rad/s: 0.55 counts per cycle
  EXPECT_FALSE(sc.jump(0, 1000.0, kC, kDt, v, 0.6, kJ));  // first sample: no reference
  const double carried = v * kDt / kC, accel = 0.5 * 0.6 / kJ * kDt * kDt / kC;
  const double slack = sc.params().jump_slack_counts;
  EXPECT_FALSE(sc.jump(0, 1000.0 + std::floor(carried + accel + slack), kC, kDt, v, 0.6, kJ));
  const double last = 1000.0 + std::floor(carried + accel + slack);
  EXPECT_TRUE(sc.jump(0, last + std::ceil(carried + accel + slack) + 1, kC, kDt, v, 0.6, kJ));
  EXPECT_TRUE(sc.jump(1, 0.0, kC, kDt, 0.0, 0.6, kJ) == false);  // arm 1's first sample
  EXPECT_TRUE(sc.jump(1, 2048.0, kC, kDt, 0.0, 0.6, kJ)) << "a flipped bit 11";
}
