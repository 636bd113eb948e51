// Sensor models: potentiometer gain/offset error, noise statistics, 12-bit quantisation and
// clamping, stuck/disconnected faults; encoder counts per revolution, reset and glitches.
#include <gtest/gtest.h>

#include "skater_sim/sensors.h"

#include <cmath>

using skater_sim::Encoder;
using skater_sim::EncoderParams;
using skater_sim::Pot;
using skater_sim::PotFault;
using skater_sim::PotParams;

TEST(Pot, NominalMapQuantisesTo12Bits)
{
  PotParams p;
  Pot pot(p);
  std::mt19937_64 rng(1);
  const double psi = 2.5;
  const uint16_t c = pot.sample(psi, rng);
  EXPECT_EQ(c, std::lround((psi - p.zero_angle) / p.range * 4095));
  // round trip within half an LSB in angle
  EXPECT_NEAR(pot.nominalAngle(c), psi, 0.5 * p.range / 4095 + 1e-12);
  EXPECT_EQ(pot.sample(-5.0, rng), 0);
  EXPECT_EQ(pot.sample(50.0, rng), 4095);
}

TEST(Pot, GainAndOffsetErrorsMakeCalibrationMatter)
{
  PotParams p;
  p.gain_error = 0.015;
  p.offset_error = 12;
  Pot pot(p);
  std::mt19937_64 rng(1);
  // nominal reading is off by more than the calibration-free tolerance a planner would accept
  const double psi = 5.0;
  const double err = pot.nominalAngle(pot.sample(psi, rng)) - psi;
  EXPECT_GT(std::abs(err), 0.05);
  // two-point calibration recovers the angle to an LSB
  const double c_lo = pot.sample(1.0, rng), c_hi = pot.sample(5.0, rng);
  const double gain = (5.0 - 1.0) / (c_hi - c_lo);
  const double psi_cal = 1.0 + (pot.sample(3.3, rng) - c_lo) * gain;
  EXPECT_NEAR(psi_cal, 3.3, 2 * p.range / 4095);
}

TEST(Pot, NoiseHasTheConfiguredStandardDeviation)
{
  PotParams p;
  p.noise_counts = 2.0;
  Pot pot(p);
  std::mt19937_64 rng(42);
  const double psi = 3.0, mean_ref = pot.expected(psi);
  double s = 0, s2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i)
  {
    const double c = pot.sample(psi, rng);
    EXPECT_EQ(c, std::floor(c));
    s += c;
    s2 += c * c;
  }
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, mean_ref, 0.05);
  // rounding adds 1/12 LSB^2 of variance
  EXPECT_NEAR(sd, std::sqrt(4.0 + 1.0 / 12), 0.05);
  // same seed, same stream
  Pot a(p), b(p);
  std::mt19937_64 r1(7), r2(7);
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(a.sample(psi, r1), b.sample(psi, r2));
}

TEST(Pot, StuckAndDisconnectedFaults)
{
  Pot pot;
  std::mt19937_64 rng(1);
  const uint16_t before = pot.sample(2.0, rng);
  pot.setFault(PotFault::kStuck);
  EXPECT_EQ(pot.sample(4.0, rng), before);
  pot.setFault(PotFault::kDisconnected);
  EXPECT_EQ(pot.sample(4.0, rng), 0);
  pot.setFault(PotFault::kNone);
  EXPECT_GT(pot.sample(4.0, rng), before);
}

TEST(Pot, ValidationNamesTheKey)
{
  PotParams p;
  p.gain_error = 0.5;
  try
  {
    p.validate("sensors/pot1");
    FAIL();
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("sensors/pot1/gain_error"), std::string::npos) << e.what();
  }
}

TEST(Encoder, CountsPerRevolutionResetAndGlitch)
{
  EncoderParams p;
  Encoder enc(p);
  EXPECT_EQ(enc.count(0.0), 0);
  EXPECT_EQ(enc.count(2 * M_PI), p.counts_per_rev);
  EXPECT_EQ(enc.count(-2 * M_PI * 3.5), -3.5 * p.counts_per_rev);
  EXPECT_EQ(enc.count(2 * M_PI / p.counts_per_rev * 10.5), 10);
  enc.zeroAt(1.0);
  EXPECT_EQ(enc.count(1.0), 0);
  enc.glitch(-3);
  EXPECT_EQ(enc.count(1.0), -3);
  enc.zeroAt(1.0);
  EXPECT_EQ(enc.count(1.0), 0);
  EncoderParams bad;
  bad.counts_per_rev = 0;
  EXPECT_THROW(bad.validate("sensors/encoder"), std::invalid_argument);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
