// Filtered differentiator: exact on ramps, gain matches its closed form |H| at several
// frequencies, attenuates quantisation noise against the raw difference, handles missed samples.
#include <gtest/gtest.h>

#include "skater_driver/velocity_estimator.h"

#include <cmath>
#include <random>

using skater_driver::VelocityEstimator;

TEST(VelocityEstimator, RampIsExactInSteadyState)
{
  VelocityEstimator f(150.0);
  const double T = 4e-4, r = 1.7;
  for (int k = 0; k < 2000; ++k)
    f.update(0.3 + r * k * T, T);
  EXPECT_NEAR(f.velocity(), r, 1e-9);
}

TEST(VelocityEstimator, MissedSampleDoesNotSpike)
{
  VelocityEstimator f(150.0);
  const double T = 4e-4, r = -2.0;
  int k = 0;
  for (; k < 2000; ++k)
    f.update(r * k * T, T);
  k += 2;  // two frames lost: next sample 3 periods later, dt given accordingly
  f.update(r * k * T, 3 * T);
  EXPECT_NEAR(f.velocity(), r, 1e-9);
}

TEST(VelocityEstimator, GainMatchesClosedForm)
{
  const double T = 4e-4, fc = 100.0;
  for (double fhz : { 2.0, 20.0, 100.0, 400.0 })
  {
    VelocityEstimator f(fc);
    const double w = 2 * M_PI * fhz;
    const int n = static_cast<int>(20.0 / fhz / T) + 5000;
    double peak = 0;
    for (int k = 0; k < n; ++k)
    {
      const double v = f.update(std::sin(w * k * T), T);
      if (k > n - static_cast<int>(2.0 / fhz / T))
        peak = std::max(peak, std::abs(v));
    }
    const double expect = VelocityEstimator::gain(f.cutoffRadPerSec(), w, T);
    EXPECT_NEAR(peak / expect, 1.0, 0.01) << fhz << " Hz";
    if (fhz <= 2.0)
      EXPECT_NEAR(peak / w, 1.0, 0.01);  // a differentiator well below the cut-off
  }
}

TEST(VelocityEstimator, AttenuatesQuantisationNoise)
{
  // 12-bit pot over ~6 rad: 1.5e-3 rad steps; a slow ramp sampled and quantised
  const double T = 4e-4, q = 6.28 / 4096, r = 0.5;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.5 * q);
  VelocityEstimator f(50.0);
  double prev = 0, se_f = 0, se_raw = 0;
  int m = 0;
  for (int k = 0; k < 20000; ++k)
  {
    const double x = std::round((1.0 + r * k * T + noise(rng)) / q) * q;
    const double v = f.update(x, T);
    if (k > 1000)
    {
      se_f += std::pow(v - r, 2);
      se_raw += std::pow((x - prev) / T - r, 2);
      ++m;
    }
    prev = x;
  }
  const double rms_f = std::sqrt(se_f / m), rms_raw = std::sqrt(se_raw / m);
  EXPECT_LT(rms_f, rms_raw / 5.0) << rms_f << " vs raw " << rms_raw;
}

TEST(VelocityEstimator, IgnoresBadInput)
{
  VelocityEstimator f(100.0);
  f.reset(1.0);
  f.update(1.001, 4e-4);
  const double v = f.velocity();
  f.update(std::nan(""), 4e-4);
  f.update(2.0, 0.0);
  f.update(2.0, -1.0);
  EXPECT_EQ(f.velocity(), v);
}
