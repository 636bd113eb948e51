// Sliding-mode law: sat is odd and bounded, the boundary layer is linear inside and switching
// outside, the output saturates, and the loop converges on a DC-motor + inertia plant with a
// 30 % inertia error and a disturbance, into the boundary layer and to |e| <= Phi / lambda.
#include <gtest/gtest.h>

#include "skater_driver/sliding_mode.h"

#include <cmath>

using skater_driver::sat;
using skater_driver::SlidingModeGains;
using skater_driver::slidingModeLaw;

TEST(Sat, OddBoundedAndIdentityInside)
{
  for (double x = -5.0; x <= 5.0; x += 0.01)
  {
    EXPECT_DOUBLE_EQ(sat(-x), -sat(x)) << x;
    EXPECT_LE(std::abs(sat(x)), 1.0);
    if (std::abs(x) <= 1.0)
      EXPECT_DOUBLE_EQ(sat(x), x);
    else
      EXPECT_DOUBLE_EQ(sat(x), x > 0 ? 1.0 : -1.0);
  }
  EXPECT_EQ(sat(std::nan("")), 0.0);
  EXPECT_EQ(sat(INFINITY), 1.0);
}

TEST(SlidingMode, BoundaryLayerLinearInsideSwitchingOutside)
{
  SlidingModeGains g;
  g.lambda = 10;
  g.phi = 2;
  g.k_switch = 50;
  g.k_pe = 0;
  g.tau_max = 1e9;
  const double J = 0.01;
  // e = 0, e_dot = s: inside |s| < Phi the feedback is J K s / Phi
  for (double s : { -1.5, -0.5, 0.0, 0.3, 1.9 })
  {
    auto o = slidingModeLaw(g, 0.0, s, 0.0, 0.0, 0.0, J);
    EXPECT_DOUBLE_EQ(o.s, s);
    EXPECT_NEAR(o.tau_fb, J * g.k_switch * s / g.phi, 1e-15);
  }
  // outside: J K sign(s), independent of |s|
  for (double s : { -30.0, -2.5, 2.01, 100.0 })
  {
    auto o = slidingModeLaw(g, 0.0, s, 0.0, 0.0, 0.0, J);
    EXPECT_NEAR(o.tau_fb, J * g.k_switch * (s > 0 ? 1 : -1), 1e-15);
  }
  // s = e_dot + lambda e, with the PE term J k_pe e added
  g.k_pe = 7;
  auto o = slidingModeLaw(g, 1.0, 0.5, 0.9, 0.2, 0.25, J);
  EXPECT_NEAR(o.e, 0.1, 1e-15);
  EXPECT_NEAR(o.e_dot, 0.3, 1e-15);
  EXPECT_NEAR(o.s, 0.3 + 10 * 0.1, 1e-14);
  EXPECT_NEAR(o.tau, 0.25 + J * (50 * 1.3 / 2 + 7 * 0.1), 1e-14);
}

TEST(SlidingMode, SaturatesAndRejectsNan)
{
  SlidingModeGains g;
  g.tau_max = 0.5;
  auto o = slidingModeLaw(g, 5.0, 0.0, 0.0, 0.0, 3.0, 1.0);
  EXPECT_DOUBLE_EQ(o.tau, 0.5);
  EXPECT_TRUE(o.saturated);
  o = slidingModeLaw(g, -5.0, 0.0, 0.0, 0.0, -3.0, 1.0);
  EXPECT_DOUBLE_EQ(o.tau, -0.5);
  o = slidingModeLaw(g, std::nan(""), 0.0, 0.0, 0.0, 0.0, 1.0);
  EXPECT_EQ(o.tau, 0.0);
  o = slidingModeLaw(g, 1.0, 0.0, 0.0, 0.0, INFINITY, 1.0);
  EXPECT_EQ(o.tau, 0.0);
}

TEST(SlidingMode, GainCheckNamesTheField)
{
  SlidingModeGains g;
  EXPECT_STREQ(g.check(), "");
  g.phi = 0;
  EXPECT_NE(std::string(g.check()).find("phi"), std::string::npos);
  g = SlidingModeGains();
  g.lambda = -1;
  EXPECT_NE(std::string(g.check()).find("lambda"), std::string::npos);
}

// DC motor + inertia: J qdd = tau - b qd + d(t), the controller's model has J_hat = J / 1.3 and
// no knowledge of b or d. Discrete control at 2500 Hz, plant integrated with 10 substeps.
TEST(SlidingMode, ConvergesOnMotorInertiaModelIntoBoundaryLayer)
{
  SlidingModeGains g;
  g.lambda = 30;
  g.phi = 1.0;
  g.k_switch = 60;
  g.k_pe = 100;
  g.tau_max = 10;
  const double J = 0.02, J_hat = J / 1.3, b = 0.02, T = 4e-4;
  double q = 1.0, qd = 0.0;  // starts 0.5 rad off the reference
  double max_s_late = 0, max_e_late = 0, s0 = 0;
  for (int k = 0; k < 5000; ++k)  // 2 s
  {
    const double t = k * T;
    const double qr = 1.5 + 0.3 * std::sin(2 * M_PI * 1.0 * t);
    const double qdr = 0.3 * 2 * M_PI * std::cos(2 * M_PI * t);
    const double qddr = -0.3 * std::pow(2 * M_PI, 2) * std::sin(2 * M_PI * t);
    const double e_dot = qdr - qd;
    const double tau_eq = J_hat * (qddr + g.lambda * e_dot);
    auto o = slidingModeLaw(g, qr, qdr, q, qd, tau_eq, J_hat);
    if (k == 0)
      s0 = std::abs(o.s);
    if (t > 1.0)
    {
      max_s_late = std::max(max_s_late, std::abs(o.s));
      max_e_late = std::max(max_e_late, std::abs(o.e));
    }
    for (int i = 0; i < 10; ++i)
    {
      const double d = 0.05 * std::sin(7.0 * (t + i * T / 10));  // unknown disturbance [N m]
      const double qdd = (o.tau - b * qd + d) / J;
      qd += qdd * T / 10;
      q += qd * T / 10;
    }
  }
  EXPECT_GT(s0, 10.0);                      // started far outside the layer
  EXPECT_LT(max_s_late, g.phi);             // reached and stays in the boundary layer
  EXPECT_LT(max_e_late, g.phi / g.lambda);  // hence |e| <= Phi / lambda
}

// Without the switching and PE terms (tau_eq only) the same plant does not track: the terms matter.
TEST(SlidingMode, FeedbackTermsAreNeeded)
{
  SlidingModeGains g;
  g.lambda = 30;
  g.phi = 1.0;
  g.k_switch = 0;
  g.k_pe = 0;
  g.tau_max = 10;
  const double J = 0.02, J_hat = J / 1.3, b = 0.02, T = 4e-4;
  double q = 1.0, qd = 0.0, max_e_late = 0;
  for (int k = 0; k < 5000; ++k)
  {
    const double t = k * T;
    const double qr = 1.5;
    auto o = slidingModeLaw(g, qr, 0.0, q, qd, J_hat * g.lambda * (0.0 - qd), J_hat);
    if (t > 1.0)
      max_e_late = std::max(max_e_late, std::abs(o.e));
    for (int i = 0; i < 10; ++i)
    {
      qd += (o.tau - b * qd + 0.05) / J * T / 10;
      q += qd * T / 10;
    }
  }
  EXPECT_GT(max_e_late, g.phi / g.lambda);
}
