// RigModel from the URDF (urdfdom) and the Lagrangian dynamics: k_ij against the formulas by hand
// from the memo's masses, Coriolis against finite differences of the Lagrangian, power balance
// d/dt T = qd' tau along a trajectory, and the free joint's momentum conservation under
// armTorques (psi3 stays consistent with Prop. 2's connection b1, b2).
#include <gtest/gtest.h>

#include "skater_driver/rig_model.h"

#include <Eigen/Dense>
#include <cmath>

using namespace skater_driver;

TEST(RigModel, ReadsLimitsAndPinnedK)
{
  const RigModel m = RigModel::fromUrdfFile(SKATER_URDF);
  for (int i = 0; i < 2; ++i)
  {
    EXPECT_DOUBLE_EQ(m.limits[i].lower, 0.848);
    EXPECT_DOUBLE_EQ(m.limits[i].upper, 5.370);
    EXPECT_GT(m.limits[i].velocity, 0);
    EXPECT_GT(m.limits[i].effort, 0);
  }
  // independent hand computation for arm 1: bar 60 g, com 0.095 m; weight 253 g at 0.162 m
  const double izz_bar = 1.836250000e-04, izz_w = 2.846250000e-05;
  const double k11 = izz_bar + 0.06 * 0.095 * 0.095 + izz_w + 0.253 * 0.162 * 0.162;
  EXPECT_NEAR(m.k11, k11, 1e-12);
  EXPECT_NEAR(m.k33, k11, 1e-12);
  // arm1 pivot at x = -0.125, arm points inward (+x) at psi1 = 0: r1.d1 < 0
  const double d1 = (0.06 * 0.095 + 0.253 * 0.162);  // first moment [kg m]
  EXPECT_NEAR(m.k12, -0.125 * d1, 1e-12);
  EXPECT_NEAR(m.k23, -0.125 * d1, 1e-12);  // arm2 rotated by pi: pivot +x, pointing -x
  EXPECT_EQ(m.k13, 0.0);
  const double k22 = 8.970000000e-04 + 2 * (3.473837500e-05 + 0.203 * 0.125 * 0.125) +
                     2 * (0.06 + 0.253) * 0.125 * 0.125;
  EXPECT_NEAR(m.k22, k22, 1e-12);
}

TEST(RigModel, BadUrdfNamesTheElement)
{
  try
  {
    RigModel::fromUrdfString("<robot name='x'><link name='world'/></robot>");
    FAIL();
  }
  catch (const ModelError& e)
  {
    EXPECT_NE(std::string(e.what()).find("free_joint"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RigModel::fromUrdfString("not xml"), ModelError);
  EXPECT_THROW(RigModel::fromUrdfFile("/nonexistent.urdf"), ModelError);
}

namespace
{
double lagrangian(const RigDynamics& d, const Vec3& q, const Vec3& qd) { return d.kineticEnergy(q, qd); }
}  // namespace

TEST(RigDynamics, CoriolisMatchesFiniteDifferenceEulerLagrange)
{
  const RigDynamics d(RigModel::fromUrdfFile(SKATER_URDF));
  const Vec3 q(1.3, 4.1, 0.7), qd(2.0, -1.5, 0.8), qdd(3.0, 1.0, -2.0);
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
  const Vec3 ddt = (dLdqd(q + qd * h + 0.5 * qdd * h * h, qd + qdd * h) -
                    dLdqd(q - qd * h + 0.5 * qdd * h * h, qd - qdd * h)) / (2 * h);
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
  const RigDynamics d(RigModel::fromUrdfFile(SKATER_URDF));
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
  Mat3 M = d.massMatrix(Vec3(p(0), p(1), 0));
  w3 = -(M(2, 0) * v(0) + M(2, 1) * v(1)) / M(2, 2);
  double max_p3 = 0, max_power_err = 0, max_w3dot_err = 0;
  for (int k = 0; k < 20000; ++k)
  {
    const double t = k * dt;
    arm(t, p, v, a);
    const Vec3 q(p(0), p(1), psi3), qd(v(0), v(1), w3);
    Eigen::Vector2d red;
    const Eigen::Vector2d tau = d.armTorques(q, qd, a, 0.0, &red);
    EXPECT_GT(red(0), 0);
    EXPECT_GT(red(1), 0);
    const double p3 = (d.massMatrix(q) * qd)(2);
    max_p3 = std::max(max_p3, std::abs(p3));
    // power balance by central difference of T along the motion
    if (k > 0 && k % 1000 == 0)
    {
      // psi3_dd from the third row
      const Mat3 Mq = d.massMatrix(q);
      const Vec3 c = d.coriolis(q, qd);
      const double w3dot = (-c(2) - Mq(2, 0) * a(0) - Mq(2, 1) * a(1)) / Mq(2, 2);
      const double h = 1e-6;
      Eigen::Vector2d p1, v1, a1, p0, v0, a0;
      arm(t + h, p1, v1, a1);
      arm(t - h, p0, v0, a0);
      const double T1 = d.kineticEnergy(Vec3(p1(0), p1(1), psi3 + w3 * h), Vec3(v1(0), v1(1), w3 + w3dot * h));
      const double T0 = d.kineticEnergy(Vec3(p0(0), p0(1), psi3 - w3 * h), Vec3(v0(0), v0(1), w3 - w3dot * h));
      const double dT = (T1 - T0) / (2 * h);
      max_power_err = std::max(max_power_err, std::abs(dT - tau.dot(v)) / (1e-3 + std::abs(dT)));
      // the free joint's row (tau_free = 0) against d/dt of the momentum-conserving w3
      auto w3of = [&](const Eigen::Vector2d& pp, const Eigen::Vector2d& vv) {
        const Mat3 Mm = d.massMatrix(Vec3(pp(0), pp(1), 0));
        return -(Mm(2, 0) * vv(0) + Mm(2, 1) * vv(1)) / Mm(2, 2);
      };
      max_w3dot_err = std::max(max_w3dot_err, std::abs((w3of(p1, v1) - w3of(p0, v0)) / (2 * h) - w3dot));
    }
    // w3 from momentum conservation (exact), psi3 by trapezoid
    arm(t + dt, p, v, a);
    const Mat3 M1 = d.massMatrix(Vec3(p(0), p(1), 0));
    const double w3n = -(M1(2, 0) * v(0) + M1(2, 1) * v(1)) / M1(2, 2);
    psi3 += 0.5 * (w3 + w3n) * dt;
    w3 = w3n;
  }
  EXPECT_LT(max_p3, 1e-12);
  EXPECT_LT(max_w3dot_err, 1e-5);
  EXPECT_LT(max_power_err, 1e-5);
}
