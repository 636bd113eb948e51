// Free-joint stick-slip friction (holds below break-away, slips above, stops without creep; the
// memo's straight-line maneuvers that "hardly move"), hard stops (stiff, damped, never pull, no
// tunnelling) and the DC motor + amplifier + DAC model.
#include <gtest/gtest.h>

#include "skater_sim/physics.h"

#include <skater_can/protocol.h>

#include <cmath>

namespace sd = skater_description;
using skater_sim::Physics;
using skater_sim::PhysicsConfig;
using skater_sim::Vec3;

namespace
{
const sd::Rig& rig()
{
  static const sd::Rig r = sd::loadRig(SKATER_URDF);
  return r;
}

PhysicsConfig frictionOnly()
{
  PhysicsConfig c = skater_sim::rigConfig(rig());
  c.free_joint.tilt_angle = 0.0;
  c.free_joint.tether_stiffness = 0.0;
  return c;
}

void hold(double& p1, double& p2)
{
  p1 = 2.0;
  p2 = 4.0;
}

}  // namespace

TEST(Stiction, HoldsBelowBreakAwayExactly)
{
  const PhysicsConfig cfg = frictionOnly();
  ASSERT_GT(cfg.free_joint.static_torque, 0.0);
  Physics sim(rig(), cfg);
  sim.reset(Vec3(0.25, 2.0, 4.0));
  sim.setArmTrajectory([](double, double& a, double& b) { hold(a, b); });
  for (double frac : { 0.5, 0.9, 0.99, -0.99 })
  {
    sim.setExternalTorque(frac * cfg.free_joint.static_torque);
    for (int c = 0; c < 2500; ++c)
      sim.stepCycle();
    EXPECT_EQ(sim.state().q(0), 0.25) << "crept at " << frac << " of break-away";
    EXPECT_TRUE(sim.state().stuck);
    // friction balances the torque exactly
    EXPECT_NEAR(sim.stats().friction_impulse, -frac * cfg.free_joint.static_torque * cfg.cycle, 1e-15);
  }
}

TEST(Stiction, SlipsAboveBreakAwayThenSticksWithoutCreep)
{
  const PhysicsConfig cfg = frictionOnly();
  Physics sim(rig(), cfg);
  sim.reset(Vec3(0.0, 2.0, 4.0));
  sim.setArmTrajectory([](double, double& a, double& b) { hold(a, b); });
  const double tau = 1.1 * cfg.free_joint.static_torque;
  sim.setExternalTorque(tau);
  const int n = 2500;  // 1 s
  for (int c = 0; c < n; ++c)
    sim.stepCycle();
  EXPECT_FALSE(sim.state().stuck);
  // arms held: I psi3'' = tau - tau_c - c psi3'  ->  psi3'(t) = (tau - tau_c)/c (1 - exp(-c t / I))
  const double I = sim.dynamics().massMatrix(sim.state().q)(0, 0);
  const double c = cfg.free_joint.damping, t = n * cfg.cycle;
  const double v_ref = (tau - cfg.free_joint.coulomb_torque) / c * (1 - std::exp(-c * t / I));
  EXPECT_NEAR(sim.velocity()(0), v_ref, 1e-3 * v_ref);
  const double x_ref = (tau - cfg.free_joint.coulomb_torque) / c * (t - I / c * (1 - std::exp(-c * t / I)));
  EXPECT_NEAR(sim.state().q(0), x_ref, 2e-3 * x_ref);
  // torque off: Coulomb friction stops it within v I / tau_c, then it stays put exactly
  sim.setExternalTorque(0.0);
  const double t_stop = v_ref * I / cfg.free_joint.coulomb_torque;
  for (int k = 0; k < int(1.2 * t_stop / cfg.cycle) + 10; ++k)
    sim.stepCycle();
  EXPECT_TRUE(sim.state().stuck);
  EXPECT_EQ(sim.velocity()(0), 0.0);
  const double parked = sim.state().q(0);
  for (int k = 0; k < 5000; ++k)
    sim.stepCycle();
  EXPECT_EQ(sim.state().q(0), parked);
}

// Memo 4.2: "on the straight line maneuvers the hardware hardly moves at all, as stiction is
// swamping the meager torques". A slow straight line in shape space: memo-ideal turns, rig not.
TEST(Stiction, SlowStraightLineManeuverDoesNotMoveTheRig)
{
  const double T = 15.0, A = 0.5;
  auto line = [=](double t, double& p1, double& p2) {
    const double s = t < T ? 0.5 * (1 - std::cos(M_PI * t / T)) : 1.0;
    p1 = 2.0 + A * s;
    p2 = 4.0 - A * s;
  };
  double moved[2];
  int i = 0;
  for (const PhysicsConfig& cfg : { skater_sim::memoIdealConfig(rig()), frictionOnly() })
  {
    Physics sim(rig(), cfg);
    sim.reset(Vec3(0.0, 2.0, 4.0));
    sim.setArmTrajectory(line);
    for (int c = 0; c < int(T / cfg.cycle); ++c)
      sim.stepCycle();
    moved[i++] = sim.state().q(0);
  }
  EXPECT_GT(std::abs(moved[0]), 1e-2) << "memo-ideal should turn on this line";
  EXPECT_EQ(moved[1], 0.0) << "stiction should hold the rig";
}

TEST(Stiction, ValidationRejectsStaticBelowCoulomb)
{
  PhysicsConfig c = frictionOnly();
  c.free_joint.static_torque = c.free_joint.coulomb_torque * 0.5;
  try
  {
    Physics sim(rig(), c);
    FAIL();
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("free_joint/static_torque"), std::string::npos) << e.what();
  }
}

TEST(HardStops, MotorDrivesArmIntoStopAndItHolds)
{
  PhysicsConfig cfg = skater_sim::memoIdealConfig(rig());
  Physics sim(rig(), cfg);
  sim.reset(Vec3(0.0, 3.0, 3.0));
  sim.setMotorsEnabled(true);
  sim.setDacCounts(0, 2047);  // saturated: full supply voltage
  const double upper = sim.dynamics().upper(0);
  double worst = -1;
  for (int c = 0; c < 5000; ++c)
  {
    sim.stepCycle();
    worst = std::max(worst, sim.state().q(1) - upper);
  }
  EXPECT_GT(worst, 0.0) << "never reached the stop";
  EXPECT_LT(worst, 0.01) << "went through the stop";
  // at rest against the stop: stall torque K_t V / R balanced by the stop spring
  const auto& m = cfg.motor;
  const double stall = m.torque_constant * m.supply_voltage / m.resistance;
  EXPECT_NEAR(sim.state().q(1) - upper, stall / cfg.stops.stiffness, 0.02 * stall / cfg.stops.stiffness);
  EXPECT_NEAR(sim.velocity()(1), 0.0, 1e-6);
  // angular momentum about the pivot stayed zero: motor torques are internal
  EXPECT_EQ(sim.angularMomentum(), 0.0);
}

TEST(HardStops, FastImpactBouncesWithoutTunnellingAndNeverPulls)
{
  PhysicsConfig cfg = skater_sim::memoIdealConfig(rig());
  for (double speed : { 8.0, 50.0, 200.0 })
  {
    Physics sim(rig(), cfg);
    const double lower = sim.dynamics().lower(1);
    sim.reset(Vec3(0.0, 3.0, lower + 0.3), Vec3(0.0, 0.0, -speed));
    const double v_in = sim.velocity()(2);
    double pen = 0, v_out = 0;
    for (int c = 0; c < 2500; ++c)
    {
      sim.stepCycle();
      pen = std::max(pen, lower - sim.state().q(2));
      if (pen > 0 && sim.state().q(2) > lower + 0.1)
      {
        v_out = sim.velocity()(2);
        break;
      }
    }
    // energy bound of an undamped spring: pen <= |v| sqrt(I / k)
    const double I = sim.dynamics().massMatrix(sim.state().q)(2, 2);
    EXPECT_GT(pen, 0.0);
    EXPECT_LT(pen, 1.05 * std::abs(v_in) * std::sqrt(I / cfg.stops.stiffness)) << speed;
    EXPECT_GT(v_out, 0.0) << "did not bounce back at " << speed << " rad/s";
    EXPECT_LT(v_out, -v_in) << "the stop added energy";
    EXPECT_GT(sim.state().q(2), lower) << "tunnelled";
  }
}

TEST(Motor, DacAmplifierSaturationAndBackEmf)
{
  PhysicsConfig cfg = skater_sim::rigConfig(rig());
  const auto& m = cfg.motor;
  Physics sim(rig(), cfg);
  const double lsb = skater_can::kDacVoltsPerCount;
  sim.setDacCounts(0, 1000);
  EXPECT_DOUBLE_EQ(sim.motorVoltage(0), m.amp_gain * 1000 * lsb);
  sim.setDacCounts(0, 2047);
  EXPECT_DOUBLE_EQ(sim.motorVoltage(0), m.supply_voltage);  // amplifier saturates
  sim.setDacCounts(1, -99999);
  EXPECT_DOUBLE_EQ(sim.motorVoltage(1), -m.supply_voltage);
  sim.setDacCounts(0, 1);
  EXPECT_DOUBLE_EQ(sim.motorVoltage(0), m.amp_gain * lsb);  // one DAC step
  // arm 1 driven at a prescribed 2 rad/s: torque = K_t (V - K_e w) / R
  const double w = 2.0;
  sim.reset(Vec3(0.0, 2.0, 4.0));
  sim.setArmTrajectory([=](double t, double& a, double& b) {
    a = 2.0 + w * t;
    b = 4.0;
  });
  sim.setDacCounts(0, 300);
  sim.setMotorsEnabled(true);
  sim.stepCycle();
  const double v = m.amp_gain * 300 * lsb;
  EXPECT_NEAR(sim.motorTorque(0), m.torque_constant * (v - m.back_emf * w) / m.resistance, 1e-9);
  sim.setMotorsEnabled(false);
  sim.stepCycle();
  EXPECT_EQ(sim.motorTorque(0), 0.0);
}

// Tether: with the arms held, psi3 is a torsional pendulum, omega = sqrt(k_t / Mq_00).
TEST(TetherAndTilt, TetherIsATorsionalSpringOnTheWinding)
{
  PhysicsConfig cfg = skater_sim::memoIdealConfig(rig());
  cfg.free_joint.tether_stiffness = 1e-3;
  cfg.free_joint.tether_neutral = 12.0;  // two turns wound
  Physics sim(rig(), cfg);
  sim.reset(Vec3(12.1, 2.0, 4.0));
  sim.setArmTrajectory([](double, double& a, double& b) { hold(a, b); });
  const double I = sim.dynamics().massMatrix(sim.state().q)(0, 0);
  const double w = std::sqrt(cfg.free_joint.tether_stiffness / I);
  const int n = int(std::round(M_PI / w / cfg.cycle));  // half a period
  for (int c = 0; c < n; ++c)
    sim.stepCycle();
  const double t = n * cfg.cycle;
  EXPECT_NEAR(sim.state().q(0), 12.0 + 0.1 * std::cos(w * t), 1e-6);
}

// Tilt: gravity along the tilted plane pulls the system's centre of mass downhill; with some
// damping the rig settles with its centre of mass pointing along the tilt direction.
TEST(TetherAndTilt, TiltSettlesTheCentreOfMassDownhill)
{
  PhysicsConfig cfg = skater_sim::memoIdealConfig(rig());
  cfg.free_joint.tilt_angle = 0.02;
  cfg.free_joint.tilt_direction = 0.7;
  cfg.free_joint.damping = 0.05;  // about critical for this pendulum
  Physics sim(rig(), cfg);
  sim.reset(Vec3(-2.0, 2.0, 4.0));
  sim.setArmTrajectory([](double, double& a, double& b) { hold(a, b); });
  for (int c = 0; c < 50000; ++c)  // 20 s
    sim.stepCycle();
  const Vec3 s = sim.dynamics().comWeights();
  const Vec3& q = sim.state().q;
  const double th[3] = { q(0) + q(1), q(0), q(0) + q(2) };
  double x = 0, y = 0;
  for (int i = 0; i < 3; ++i)
  {
    x += s(i) * std::cos(th[i]);
    y += s(i) * std::sin(th[i]);
  }
  ASSERT_GT(std::hypot(x, y), 1e-3) << "this shape has its centre of mass off the pivot";
  EXPECT_NEAR(std::remainder(std::atan2(y, x) - 0.7, 2 * M_PI), 0.0, 1e-3);
  EXPECT_NEAR(sim.velocity()(0), 0.0, 1e-4);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
