// The controller's state estimate (estimator.h) fed by hand: the first frame initialises at the
// pot map's angle at rest; a ramp's velocity is its slope; a missed frame is one longer interval,
// not a spike; a pot jump is a fault and restarts the estimates at the reading; a reading that
// does not move under a torque that would move a healthy arm is stuck (only while driven); the
// encoder count is psi3; a new map restarts the estimates on it.
#include "skater_driver/estimator.h"
#include "skater_driver/faults.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace skater_driver;

namespace
{
const double kT = 4e-4;

std::array<PotMap, 2> maps(double gain = 0.00145, double offset = 0.2)
{
  std::array<PotMap, 2> m;
  for (auto& p : m)
  {
    p.gain = gain;
    p.offset = offset;
  }
  return m;
}

DriveState drive(bool driven, double tau_net = 0.0)
{
  DriveState d;
  d.driven = driven;
  d.tau_net = { { tau_net, tau_net } };
  d.tau_max = { { 0.6, 0.6 } };
  d.inertia = { { 4e-3, 4e-3 } };
  return d;
}
}  // namespace

TEST(StateEstimator, FirstFrameInitialisesAtRestOnTheMap)
{
  StateEstimator e(EstimatorParams(), maps());
  EXPECT_FALSE(e.ready());
  EXPECT_EQ(e.update(false, { { 1000, 2000 } }, 0, kT, drive(false)), 0u);
  EXPECT_FALSE(e.ready()) << "no frame, no state";
  EXPECT_EQ(e.update(true, { { 1000, 2000 } }, 500, kT, drive(false)), 0u);
  ASSERT_TRUE(e.ready());
  EXPECT_DOUBLE_EQ(e.q()[0], 0.00145 * 1000 + 0.2);
  EXPECT_DOUBLE_EQ(e.q()[1], 0.00145 * 2000 + 0.2);
  EXPECT_EQ(e.qd()[0], 0.0);
  EXPECT_EQ(e.qLp()[1], e.q()[1]);
  EXPECT_DOUBLE_EQ(e.psi3(), 2 * M_PI * 500 / 2000);  // 2000 counts per revolution
  EXPECT_EQ(e.encoder(), 500);
}

TEST(StateEstimator, RampVelocityIsItsSlopeAndAMissedFrameIsNoSpike)
{
  // 1 count per cycle = 0.00145 rad / 0.4 ms = 3.625 rad/s: the filtered differentiator is exact
  // on a ramp in steady state (velocity_estimator.h); a missed frame gives one interval of 2T
  // with 2 counts, the same slope
  EstimatorParams p;
  StateEstimator e(p, maps());
  const double slope = 0.00145 / kT;
  int n = 500;
  e.update(true, { { uint16_t(n), 2000 } }, 0, kT, drive(false));
  for (int k = 0; k < 500; ++k)
  {
    ++n;
    ASSERT_EQ(e.update(true, { { uint16_t(n), 2000 } }, 0, kT, drive(false)), 0u);
  }
  EXPECT_NEAR(e.qd()[0], slope, 1e-9 * slope);
  EXPECT_NEAR(e.qd()[1], 0.0, 1e-12);
  e.update(false, { { 0, 0 } }, 0, kT, drive(false));  // lost: the estimate holds
  EXPECT_NEAR(e.qd()[0], slope, 1e-9 * slope);
  n += 2;
  e.update(true, { { uint16_t(n), 2000 } }, 0, kT, drive(false));
  EXPECT_NEAR(e.qd()[0], slope, 1e-6 * slope) << "2 counts over 2 periods";
  // the slow estimate (5 Hz, second order) follows the ramp's slope too, later
  // (1.2 s of ramp: ~40 of its time constants)
  while (n < 4095)
    e.update(true, { { uint16_t(++n), 2000 } }, 0, kT, drive(false));
  EXPECT_NEAR(e.qdSlow()[0], slope, 1e-6 * slope);
}

TEST(StateEstimator, AJumpIsAFaultAndNeverReachesTheEstimates)
{
  // at rest the arm can move tau_max dt^2 / (2 J c) = 0.6 * 1.6e-7 / (2 * 4e-3 * 1.45e-3) = 0.008
  // counts plus the slack (8 counts) in one sample: 8 counts is not a jump, 9 is
  const auto atRest = [] {
    StateEstimator e(EstimatorParams(), maps());
    for (int k = 0; k < 10; ++k)
      e.update(true, { { 1000, 2000 } }, 0, kT, drive(true));
    return e;
  };
  StateEstimator ok = atRest();
  EXPECT_EQ(ok.update(true, { { 1008, 2000 } }, 0, kT, drive(true)), 0u);
  StateEstimator e = atRest();
  EXPECT_EQ(e.update(true, { { 1009, 2000 } }, 0, kT, drive(true)), fault::kSensorJump);
  EXPECT_DOUBLE_EQ(e.q()[0], 0.00145 * 1009 + 0.2) << "restarted at the reading";
  EXPECT_EQ(e.qd()[0], 0.0) << "no velocity spike";
  EXPECT_EQ(e.qLp()[0], e.q()[0]);
  EXPECT_EQ(e.update(true, { { 1009, 2000 } }, 0, kT, drive(true)), 0u) << "the next sample starts afresh";
}

TEST(StateEstimator, StuckOnlyWhileDriven)
{
  // 0.05 N m beyond what keeps the arm still, J = 4e-3: D = tau t^2 / (2 J) reaches 16 counts
  // (stuck_counts) * 0.00145 rad at t = sqrt(2 * 16 * 0.00145 * 4e-3 / 0.05) = 61 ms = 152 cycles
  StateEstimator e(EstimatorParams(), maps());
  e.update(true, { { 1000, 2000 } }, 0, kT, drive(true));
  int stuck_at = -1;
  for (int k = 0; k < 1000 && stuck_at < 0; ++k)
    if (e.update(true, { { 1000, 2000 } }, 0, kT, drive(true, 0.05)) & fault::kSensorStuck)
      stuck_at = k;
  const double t = std::sqrt(2 * 16 * 0.00145 * 4e-3 / 0.05);
  EXPECT_NEAR(stuck_at, t / kT, 2.0);
  StateEstimator idle(EstimatorParams(), maps());
  for (int k = 0; k < 2000; ++k)
    ASSERT_EQ(idle.update(true, { { 1000, 2000 } }, 0, kT, drive(false, 0.05)), 0u) << "motors off: never stuck";
}

TEST(StateEstimator, NewMapsRestartTheEstimatesOnThem)
{
  StateEstimator e(EstimatorParams(), maps());
  int n = 1000;
  e.update(true, { { uint16_t(n), 2000 } }, 0, kT, drive(false));
  for (int k = 0; k < 100; ++k)
    e.update(true, { { uint16_t(++n), 2000 } }, 0, kT, drive(false));
  ASSERT_GT(e.qd()[0], 1.0);
  e.setMaps(maps(0.0015, 0.1));
  EXPECT_DOUBLE_EQ(e.q()[0], 0.0015 * n + 0.1);
  EXPECT_EQ(e.qd()[0], 0.0);
  EXPECT_EQ(e.maps()[1].gain, 0.0015);
}
