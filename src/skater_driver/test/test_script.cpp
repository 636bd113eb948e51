// Script interpolation: passes through the knots, C2 (position, velocity and acceleration
// continuous across knots), derivatives consistent with finite differences, holds outside.
#include <gtest/gtest.h>

#include "skater_driver/script.h"

#include <cmath>

using namespace skater_driver;

namespace
{
Script sineScript(bool with_v, bool with_a, int n = 21)
{
  Script s;
  s.joint_names = { "arm1_joint", "arm2_joint" };
  for (int i = 0; i < n; ++i)
  {
    const double t = 0.1 * i + 0.01 * (i % 3);  // uneven spacing
    s.times.push_back(t);
    s.positions.push_back({ 2.5 + 0.5 * std::sin(3 * t), 3.0 + 0.4 * std::cos(2 * t) });
    if (with_v)
      s.velocities.push_back({ 1.5 * std::cos(3 * t), -0.8 * std::sin(2 * t) });
    if (with_a)
      s.accelerations.push_back({ -4.5 * std::sin(3 * t), -1.6 * std::cos(2 * t) });
  }
  return s;
}

void checkC2AndConsistent(const Script& s, bool exact_v, bool exact_a)
{
  ScriptInterpolator f(s);
  const double eps = 1e-7;
  for (std::size_t i = 0; i < s.times.size(); ++i)
  {
    const double t = s.times[i];
    const Reference r = f.evaluate(t);
    for (int j = 0; j < 2; ++j)
    {
      EXPECT_NEAR(r.q[j], s.positions[i][j], 1e-12);
      if (exact_v && i > 0 && i + 1 < s.times.size())
        EXPECT_NEAR(r.qd[j], s.velocities[i][j], 1e-9);
      if (exact_a && i > 0 && i + 1 < s.times.size())
        EXPECT_NEAR(r.qdd[j], s.accelerations[i][j], 1e-8);
    }
    if (i == 0 || i + 1 == s.times.size())
      continue;
    // continuity across the knot (left vs right limit)
    const Reference a = f.evaluate(t - eps), b = f.evaluate(t + eps);
    for (int j = 0; j < 2; ++j)
    {
      EXPECT_NEAR(a.q[j], b.q[j], 1e-5);
      EXPECT_NEAR(a.qd[j], b.qd[j], 1e-4);
      EXPECT_NEAR(a.qdd[j], b.qdd[j], 1e-3) << "acceleration jump at knot " << i;
    }
  }
  // derivatives vs central differences inside segments
  for (double t = 0.013; t < s.times.back() - 0.01; t += 0.0371)
  {
    const double h = 1e-5;
    const Reference r = f.evaluate(t), p = f.evaluate(t + h), m = f.evaluate(t - h);
    for (int j = 0; j < 2; ++j)
    {
      EXPECT_NEAR(r.qd[j], (p.q[j] - m.q[j]) / (2 * h), 1e-5);
      EXPECT_NEAR(r.qdd[j], (p.qd[j] - m.qd[j]) / (2 * h), 1e-4);
    }
  }
}
}  // namespace

TEST(Script, QuinticHermiteEndpoints)
{
  const auto c = quinticHermite(1.0, 2.0, 3.0, -1.0, 0.5, -4.0, 0.7);
  auto ev = [&](double x, int d) {
    double p = 0;
    for (int k = d; k < 6; ++k)
    {
      double f = 1;
      for (int m = 0; m < d; ++m)
        f *= (k - m);
      p += f * c[k] * std::pow(x, k - d);
    }
    return p;
  };
  EXPECT_NEAR(ev(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(ev(0, 1), 2.0, 1e-12);
  EXPECT_NEAR(ev(0, 2), 3.0, 1e-12);
  EXPECT_NEAR(ev(0.7, 0), -1.0, 1e-12);
  EXPECT_NEAR(ev(0.7, 1), 0.5, 1e-11);
  EXPECT_NEAR(ev(0.7, 2), -4.0, 1e-10);
}

TEST(Script, FullStateIsC2AndExact)
{
  checkC2AndConsistent(sineScript(true, true), true, true);
}
TEST(Script, PositionsAndVelocitiesC2)
{
  checkC2AndConsistent(sineScript(true, false), true, false);
}
TEST(Script, PositionsOnlyClampedSplineC2)
{
  const Script s = sineScript(false, false);
  checkC2AndConsistent(s, false, false);
  ScriptInterpolator f(s);
  const Reference a = f.evaluate(s.times.front() + 1e-9), b = f.evaluate(s.times.back() - 1e-9);
  EXPECT_NEAR(a.qd[0], 0.0, 1e-6);  // clamped: zero velocity at both ends
  EXPECT_NEAR(b.qd[1], 0.0, 1e-6);
}

TEST(Script, QuinticPolynomialIsReproduced)
{
  // quintic Hermite with exact data of a degree-5 polynomial reproduces it everywhere
  Script s;
  s.joint_names = { "arm1_joint", "arm2_joint" };
  auto p = [](double t) { return 2 + t - 0.5 * t * t + 0.3 * std::pow(t, 3) - 0.1 * std::pow(t, 5); };
  auto v = [](double t) { return 1 - t + 0.9 * t * t - 0.5 * std::pow(t, 4); };
  auto a = [](double t) { return -1 + 1.8 * t - 2.0 * std::pow(t, 3); };
  for (double t : { 0.0, 0.4, 1.1, 1.5 })
  {
    s.times.push_back(t);
    s.positions.push_back({ p(t), p(t) });
    s.velocities.push_back({ v(t), v(t) });
    s.accelerations.push_back({ a(t), a(t) });
  }
  ScriptInterpolator f(s);
  for (double t = 0; t < 1.495; t += 0.01)
  {
    const Reference r = f.evaluate(t);
    EXPECT_NEAR(r.q[0], p(t), 1e-12);
    EXPECT_NEAR(r.qd[1], v(t), 1e-11);
    EXPECT_NEAR(r.qdd[0], a(t), 1e-10);
  }
}

TEST(Script, HoldsOutsideAndRandomAccess)
{
  const Script s = sineScript(true, true);
  ScriptInterpolator f(s);
  Reference r = f.evaluate(-1.0);
  EXPECT_DOUBLE_EQ(r.q[0], s.positions[0][0]);
  EXPECT_EQ(r.qd[0], 0.0);
  r = f.evaluate(100.0);
  EXPECT_NEAR(r.q[1], s.positions.back()[1], 1e-12);
  EXPECT_EQ(r.qdd[1], 0.0);
  // backwards jumps still give the right segment
  const Reference late = f.evaluate(1.7), early = f.evaluate(0.35);
  ScriptInterpolator g(s);
  EXPECT_DOUBLE_EQ(early.q[0], g.evaluate(0.35).q[0]);
  EXPECT_DOUBLE_EQ(late.q[0], g.evaluate(1.7).q[0]);
  EXPECT_THROW(ScriptInterpolator{ Script() }, std::invalid_argument);
}
