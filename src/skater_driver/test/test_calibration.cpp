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
  for (int i = 0; i < n; ++i)
    v.push_back(std::round((angle - offset) / gain + nd(rng)));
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

// ------------------------------------------------------------------- the calibration motion
#include "skater_driver/calibration_motion.h"

namespace
{
/// An arm that follows its reference at up to 1 rad/s and stops hard at the URDF limits; its pot
/// reads the true map, the driver sees the nominal one.
struct ModelArms
{
  std::array<double, 2> q{ { 2.5, 3.5 } };  // true angles [rad]
  double true_gain = 5.93 / 4095 * 0.985, true_offset = 0.25;
  double nominal_gain = 5.93 / 4095, nominal_offset = 0.2;
  std::array<skater_description::JointLimits, 2> lim;
  ModelArms()
  {
    for (auto& l : lim)
    {
      l.lower = 0.848;
      l.upper = 5.370;
    }
  }
  std::array<uint16_t, 2> pot() const
  {
    return { { uint16_t(std::lround((q[0] - true_offset) / true_gain)),
               uint16_t(std::lround((q[1] - true_offset) / true_gain)) } };
  }
  std::array<double, 2> seen() const
  {
    const auto p = pot();
    return { { nominal_gain * p[0] + nominal_offset, nominal_gain * p[1] + nominal_offset } };
  }
  void follow(const Reference& r, double T)
  {
    for (int j = 0; j < 2; ++j)
    {
      // the servo acts on the driver's (nominal) angles: move the true arm by the seen error
      const double e = r.q[j] - seen()[j];
      q[j] += std::max(-1.0 * T, std::min(1.0 * T, e));
      q[j] = std::max(lim[j].lower, std::min(lim[j].upper, q[j]));
    }
  }
};
}  // namespace

TEST(CalibrationMotion, SamplesBothStopsOfEachArmAndTheFitRecoversThePot)
{
  ModelArms arms;
  CalibrationParams p;
  p.speed = 0.8;
  const double T = 4e-4;
  CalibrationMotion m(p, arms.lim, T);
  double t = 0.0;
  m.start(9, t, arms.seen());
  std::array<double, 2> hold = arms.seen();
  const std::array<double, 2> hold0 = hold;
  CalibrationMotion::Status st = CalibrationMotion::Status::kRunning;
  bool arm2_started = false;
  int cycles = 0;
  while (st == CalibrationMotion::Status::kRunning && cycles < 200000)
  {
    Reference r;
    std::array<double, 2> tau_max{ { 0.6, 0.6 } };
    st = m.step(t, arms.seen(), arms.pot(), hold, r, tau_max);
    // one arm at a time: the other holds its reference, the seeking arm's torque is limited
    const int seeking = std::abs(r.q[0] - hold[0]) > 1e-12 ? 0 : 1;
    arm2_started = arm2_started || seeking == 1;
    if (!arm2_started)
    {
      ASSERT_EQ(r.q[1], hold0[1]) << "cycle " << cycles;
      if (m.data().n[0][1] == 0)
        ASSERT_LE(tau_max[0], p.torque);
    }
    arms.follow(r, T);
    t += T;
    ++cycles;
  }
  ASSERT_EQ(st, CalibrationMotion::Status::kDone) << cycles << " cycles";
  EXPECT_EQ(m.id(), 9u);
  const CalibrationData& d = m.data();
  for (int a = 0; a < 2; ++a)
    for (int s = 0; s < 2; ++s)
    {
      ASSERT_EQ(d.n[a][s], p.samples);
      const double stop = s == 0 ? arms.lim[a].lower : arms.lim[a].upper;
      const double counts = std::lround((stop - arms.true_offset) / arms.true_gain);
      for (int k = 0; k < d.n[a][s]; ++k)
        ASSERT_EQ(d.counts[a][s][k], counts) << "arm " << a << " stop " << s;
    }
  // both back in the middle of the travel (in the nominal angles the motion saw)
  for (int a = 0; a < 2; ++a)
    EXPECT_DOUBLE_EQ(hold[a], 0.5 * (0.848 + 5.370));
  // the fit of the readings recovers the true map to the pot's quantisation: each stop's counts
  // are rounded by |delta| <= 1/2, so the gain is off by <= 1 count over the span between the
  // stops and the offset by <= g (1/2 + (lower - offset) / (upper - lower))
  for (int a = 0; a < 2; ++a)
  {
    std::vector<double> lo(d.counts[a][0].begin(), d.counts[a][0].begin() + d.n[a][0]);
    std::vector<double> hi(d.counts[a][1].begin(), d.counts[a][1].begin() + d.n[a][1]);
    const PotMap f = fitPotentiometer(lo, 0.848, hi, 5.370);
    const double span = (5.370 - 0.848) / arms.true_gain;
    EXPECT_NEAR(f.gain / arms.true_gain, 1.0, 1.0 / span);
    EXPECT_NEAR(f.offset, arms.true_offset,
                arms.true_gain * (0.5 + (0.848 - arms.true_offset) / (5.370 - 0.848)) + 1e-12);
  }
}

TEST(CalibrationMotion, AnArmThatMovesWhileSampledIsSampledAgainFromItsNewRest)
{
  // arm 1 against its lower stop from the start; after 100 readings it gives way by 0.03 rad
  // (> stall_motion) and rests there: every reading kept is from the second rest
  ModelArms arms;
  CalibrationParams p;
  const double T = 4e-4;
  CalibrationMotion m(p, arms.lim, T);
  std::array<double, 2> q{ { 0.848, 3.5 } }, hold = q;
  std::array<uint16_t, 2> pot{ { 500, 2000 } };
  m.start(1, 0.0, q);
  bool moved = false;
  int k = 0;
  for (; k < 20000 && m.data().n[0][0] < p.samples; ++k)
  {
    if (!moved && m.data().n[0][0] == 100)
    {
      moved = true;
      q[0] = 0.878;
      pot[0] = 520;
    }
    Reference r;
    std::array<double, 2> tau_max{ { 0.6, 0.6 } };
    ASSERT_EQ(m.step(k * T, q, pot, hold, r, tau_max), CalibrationMotion::Status::kRunning);
  }
  ASSERT_TRUE(moved);
  ASSERT_EQ(m.data().n[0][0], p.samples) << k << " cycles";
  for (int i = 0; i < p.samples; ++i)
    ASSERT_EQ(m.data().counts[0][0][i], 520) << "reading " << i;
}

TEST(CalibrationMotion, FailsWhenAStopIsNotFoundInTime)
{
  ModelArms arms;
  CalibrationParams p;
  p.timeout = 0.5;  // 0.4 rad/s: the lower stop is 1.6 rad (4 s) away
  const double T = 4e-4;
  CalibrationMotion m(p, arms.lim, T);
  std::array<double, 2> hold = arms.seen();
  m.start(3, 1.0, arms.seen());
  int k = 0;
  CalibrationMotion::Status st = CalibrationMotion::Status::kRunning;
  for (; k < 10000 && st == CalibrationMotion::Status::kRunning; ++k)
  {
    Reference r;
    std::array<double, 2> tau_max{ { 0.6, 0.6 } };
    st = m.step(1.0 + k * T, arms.seen(), arms.pot(), hold, r, tau_max);
    arms.follow(r, T);
  }
  EXPECT_EQ(st, CalibrationMotion::Status::kFailed);
  EXPECT_NEAR((k - 1) * T, p.timeout, 1.5 * T) << "the first cycle after the timeout";
}
