// RigDynamics (the workspace's one mass matrix, q = (psi3, psi1, psi2)): the Coriolis vector
// against finite differences of the Lagrangian (Euler-Lagrange), the power balance
// d/dt T = qd' tau along a prescribed arm motion, and the free joint's momentum conservation
// under armTorques (psi3 consistent with Prop. 2's connection). The mass matrix itself is
// checked against the bodies' geometric kinetic energy in skater_sim's test_physics.
#include "skater_description/rig_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

using namespace skater_description;

namespace
{
double lagrangian(const RigDynamics& d, const Vec3& q, const Vec3& qd)
{
  return d.kinetic(q, qd);
}
}  // namespace

TEST(RigDynamics, CoriolisMatchesFiniteDifferenceEulerLagrange)
{
  const RigDynamics d(loadRig(SKATER_URDF), InertiaMode::kPinned, 2.4e-6);
  const Vec3 q(0.7, 1.3, 4.1), qd(0.8, 2.0, -1.5), qdd(-2.0, 3.0, 1.0);  // (psi3, psi1, psi2)
  // tau = d/dt dL/dqd - dL/dq, by central differences along q(t) = q + qd t + qdd t^2/2
  const double h = 1e-5;
  auto dLdqd = [&](const Vec3& qq, const Vec3& vv) {
    Vec3 g;
    for (int i = 0; i < 3; ++i)
    {
      Vec3 e = Vec3::Zero();
      e(i) = h;
      g(i) = (lagrangian(d, qq, vv + e) - lagrangian(d, qq, vv - e)) / (2 * h);
    }
    return g;
  };
  const Vec3 ddt =
      (dLdqd(q + qd * h + 0.5 * qdd * h * h, qd + qdd * h) - dLdqd(q - qd * h + 0.5 * qdd * h * h, qd - qdd * h)) /
      (2 * h);
  Vec3 dLdq;
  for (int i = 0; i < 3; ++i)
  {
    Vec3 e = Vec3::Zero();
    e(i) = h;
    dLdq(i) = (lagrangian(d, q + e, qd) - lagrangian(d, q - e, qd)) / (2 * h);
  }
  const Vec3 tau_fd = ddt - dLdq;
  const Vec3 tau = d.massMatrix(q) * qdd + d.coriolis(q, qd);
  EXPECT_LT((tau - tau_fd).norm(), 1e-6 * (1 + tau.norm())) << tau.transpose() << " vs " << tau_fd.transpose();
}

TEST(RigDynamics, ArmTorquesConserveMomentumAndBalancePower)
{
  const RigDynamics d(loadRig(SKATER_URDF), InertiaMode::kPinned, 2.4e-6);
  // prescribed arm motion; integrate psi3 from the free joint's row (tau_free = 0) with RK4 on
  // the momentum p3 = (M qd)_3 which must stay constant, and check d/dt T = tau_arm . qd_arm
  auto arm = [](double t, Eigen::Vector2d& p, Eigen::Vector2d& v, Eigen::Vector2d& a) {
    p << 2.5 + 0.8 * std::sin(3 * t), 3.0 + 0.7 * std::cos(3 * t);
    v << 2.4 * std::cos(3 * t), -2.1 * std::sin(3 * t);
    a << -7.2 * std::sin(3 * t), -6.3 * std::cos(3 * t);
  };
  const double dt = 1e-4;
  double psi3 = 0.0, w3 = 0.0;
  Eigen::Vector2d p, v, a;
  arm(0, p, v, a);
  // momentum-consistent initial w3: (M qd)_3 = 0
  Mat3 M = d.massMatrix(Vec3(0, p(0), p(1)));
  w3 = -(M(0, 1) * v(0) + M(0, 2) * v(1)) / M(0, 0);
  double max_p3 = 0, max_power_err = 0, max_w3dot_err = 0;
  for (int k = 0; k < 20000; ++k)
  {
    const double t = k * dt;
    arm(t, p, v, a);
    const Vec3 q(psi3, p(0), p(1)), qd(w3, v(0), v(1));
    Eigen::Vector2d red;
    const Eigen::Vector2d tau = d.armTorques(q, qd, a, 0.0, &red);
    EXPECT_GT(red(0), 0);
    EXPECT_GT(red(1), 0);
    const double p3 = (d.massMatrix(q) * qd)(0);
    max_p3 = std::max(max_p3, std::abs(p3));
    // power balance by central difference of T along the motion
    if (k > 0 && k % 1000 == 0)
    {
      // psi3_dd from the third row
      const Mat3 Mq = d.massMatrix(q);
      const Vec3 c = d.coriolis(q, qd);
      const double w3dot = (-c(0) - Mq(0, 1) * a(0) - Mq(0, 2) * a(1)) / Mq(0, 0);
      const double h = 1e-6;
      Eigen::Vector2d p1, v1, a1, p0, v0, a0;
      arm(t + h, p1, v1, a1);
      arm(t - h, p0, v0, a0);
      const double T1 = d.kinetic(Vec3(psi3 + w3 * h, p1(0), p1(1)), Vec3(w3 + w3dot * h, v1(0), v1(1)));
      const double T0 = d.kinetic(Vec3(psi3 - w3 * h, p0(0), p0(1)), Vec3(w3 - w3dot * h, v0(0), v0(1)));
      const double dT = (T1 - T0) / (2 * h);
      max_power_err = std::max(max_power_err, std::abs(dT - tau.dot(v)) / (1e-3 + std::abs(dT)));
      // the free joint's row (tau_free = 0) against d/dt of the momentum-conserving w3
      auto w3of = [&](const Eigen::Vector2d& pp, const Eigen::Vector2d& vv) {
        const Mat3 Mm = d.massMatrix(Vec3(0, pp(0), pp(1)));
        return -(Mm(0, 1) * vv(0) + Mm(0, 2) * vv(1)) / Mm(0, 0);
      };
      max_w3dot_err = std::max(max_w3dot_err, std::abs((w3of(p1, v1) - w3of(p0, v0)) / (2 * h) - w3dot));
    }
    // w3 from momentum conservation (exact), psi3 by trapezoid
    arm(t + dt, p, v, a);
    const Mat3 M1 = d.massMatrix(Vec3(0, p(0), p(1)));
    const double w3n = -(M1(0, 1) * v(0) + M1(0, 2) * v(1)) / M1(0, 0);
    psi3 += 0.5 * (w3 + w3n) * dt;
    w3 = w3n;
  }
  EXPECT_LT(max_p3, 1e-12);
  EXPECT_LT(max_w3dot_err, 1e-5);
  EXPECT_LT(max_power_err, 1e-5);
}

TEST(RigDynamics, RotorInertiaMovesFromTheMiddleBodyToTheArms)
{
  const Rig rig = loadRig(SKATER_URDF);
  const RigDynamics a(rig), b(rig, InertiaMode::kPinned, 3e-6);
  EXPECT_NEAR(b.k().k11 - a.k().k11, 3e-6, 1e-18);
  EXPECT_NEAR(b.k().k33 - a.k().k33, 3e-6, 1e-18);
  EXPECT_NEAR(b.k().k22 - a.k().k22, -6e-6, 1e-18);
  // the rigid rig's inertia about the pivot is unchanged: the rotors are still aboard
  EXPECT_NEAR(b.massMatrix(Vec3(0, 2, 4))(0, 0), a.massMatrix(Vec3(0, 2, 4))(0, 0), 1e-15);
  EXPECT_THROW(RigDynamics(rig, InertiaMode::kPinned, -1e-9), ModelError);
}

TEST(RigDynamics, LimitsAreTheUrdfJoints)
{
  const Rig rig = loadRig(SKATER_URDF);
  const RigDynamics d(rig);
  EXPECT_EQ(d.limit(0).lower, rig.limits.at(kArm1Joint).lower);
  EXPECT_EQ(d.limit(0).upper, rig.limits.at(kArm1Joint).upper);
  EXPECT_EQ(d.limit(1).lower, rig.limits.at(kArm2Joint).lower);
  EXPECT_EQ(d.limit(1).effort, rig.limits.at(kArm2Joint).effort);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
