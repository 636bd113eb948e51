// Potentiometer fit: recovers gain/offset exactly without noise and within statistics with
// noise, the residual equals the noise level, bad input throws, YAML round-trips, a bad file
// names the key.
#include <gtest/gtest.h>

#include "skater_driver/calibration.h"

#include <cstdio>
#include <fstream>
#include <random>

using namespace skater_driver;

namespace
{
std::vector<double> readings(double angle, double gain, double offset, double noise_counts, int n, std::mt19937& rng)
{
  std::normal_distribution<double> nd(0.0, noise_counts);
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(std::round((angle - offset) / gain + nd(rng)));
  return v;
}
}  // namespace

TEST(Calibration, ExactWithoutNoise)
{
  const double g = 6.2832 / 4096 * 1.03, o = -0.11;
  const PotMap m = fitPotentiometer({ (0.848 - o) / g }, 0.848, { (5.370 - o) / g, (5.370 - o) / g }, 5.370);
  EXPECT_NEAR(m.gain, g, 1e-12);
  EXPECT_NEAR(m.offset, o, 1e-10);
  EXPECT_NEAR(m.residual, 0.0, 1e-10);
  EXPECT_EQ(m.samples, 3u);
  EXPECT_NEAR(m.angle(m.counts(2.0)), 2.0, 1e-12);
}

TEST(Calibration, NoisyFitAndResidual)
{
  std::mt19937 rng(7);
  const double g = -6.2832 / 4096 * 0.97, o = 6.0;  // a reversed potentiometer
  const auto lo = readings(0.848, g, o, 2.0, 500, rng), hi = readings(5.370, g, o, 2.0, 500, rng);
  const PotMap m = fitPotentiometer(lo, 0.848, hi, 5.370);
  EXPECT_NEAR(m.gain / g, 1.0, 2e-3);
  EXPECT_NEAR(m.angle(m.counts(0.848)), 0.848, 1e-12);
  EXPECT_NEAR(m.counts(3.0), (3.0 - o) / g, 1.0);  // within a count at mid-range
  // residual ~ noise (2 counts, plus rounding) in angle units
  const double expect = std::abs(g) * std::sqrt(4.0 + 1.0 / 12);
  EXPECT_NEAR(m.residual / expect, 1.0, 0.1);
}

TEST(Calibration, BadInputThrows)
{
  EXPECT_THROW(fitPotentiometer({}, 0.848, { 1.0 }, 5.370), std::invalid_argument);
  EXPECT_THROW(fitPotentiometer({ 100.0, 100.0 }, 0.848, { 100.0 }, 5.370), std::invalid_argument);
}

TEST(Calibration, YamlRoundTripAndErrors)
{
  PotCalibration c;
  c.arm[0] = { 1.53e-3, 0.1234567890123, 2.1e-4, 800 };
  c.arm[1] = { -1.49e-3, 6.01, 1.9e-4, 800 };
  c.fitted = true;
  c.stamp = "test";
  const std::string path = ::testing::TempDir() + "/skater_cal_test.yaml";
  c.saveYaml(path);
  const PotCalibration r = PotCalibration::loadYaml(path);
  for (int i = 0; i < 2; ++i)
  {
    EXPECT_DOUBLE_EQ(r.arm[i].gain, c.arm[i].gain);
    EXPECT_DOUBLE_EQ(r.arm[i].offset, c.arm[i].offset);
    EXPECT_DOUBLE_EQ(r.arm[i].residual, c.arm[i].residual);
    EXPECT_EQ(r.arm[i].samples, 800u);
  }
  EXPECT_TRUE(r.fitted);
  {
    std::ofstream f(path);
    f << "arm1_joint: {gain: 0.0015, offset: 0.1}\n";
  }
  try
  {
    PotCalibration::loadYaml(path);
    FAIL();
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("arm2_joint"), std::string::npos) << e.what();
  }
  {
    std::ofstream f(path);
    f << "arm1_joint: {gain: 0.0, offset: 0.1}\narm2_joint: {gain: 0.001, offset: 0.1}\n";
  }
  try
  {
    PotCalibration::loadYaml(path);
    FAIL();
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("arm1.gain"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PotCalibration::loadYaml("/nonexistent/cal.yaml"), std::runtime_error);
  std::remove(path.c_str());
}
