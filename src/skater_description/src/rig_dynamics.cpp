// The rig's mass matrix in q = (psi3, psi1, psi2), its derivatives and the arm torques
// (rig_dynamics.h has the equations).
#include "skater_description/rig_dynamics.h"

#include <Eigen/Dense>

#include <cmath>

namespace skater_description
{
Mat3 shapeSelection()
{
  Mat3 s;
  s << 1, 1, 0, 1, 0, 0, 1, 0, 1;
  return s;
}

RigDynamics::RigDynamics(const Rig& rig, InertiaMode mode, double rotor_inertia)
  : rig_(rig), mode_(mode), rotor_inertia_(rotor_inertia)
{
  if (!(rotor_inertia >= 0.0))
    throw ModelError("rotor inertia " + std::to_string(rotor_inertia) + " kg m^2 is negative");
  k_ = inertiaCoefficients(rig, mode);
  k_.k11 += rotor_inertia;
  k_.k33 += rotor_inertia;
  k_.k22 -= 2 * rotor_inertia;
  // Mq = S^T M_theta S with M_theta = K0 + E12 cos psi1 + E23 cos psi2 + E13 cos(psi1 - psi2): the
  // theta-space formula (Prop. 2) is implemented once, KCoefficients::massMatrix; its four
  // constant parts are read off it at shapes where each cosine is 0 or +-1
  const double h = 0.5 * M_PI;
  const Mat3 a = k_.massMatrix(h, h), b = k_.massMatrix(h, -h);  // K0 + E13, K0 - E13
  const Mat3 k0 = 0.5 * (a + b), e13 = 0.5 * (a - b);
  const Mat3 e12 = k_.massMatrix(0.0, h) - k0, e23 = k_.massMatrix(h, 0.0) - k0;
  const Mat3 S = shapeSelection();
  c0_ = S.transpose() * k0 * S;
  c1_ = S.transpose() * e12 * S;
  c2_ = S.transpose() * e23 * S;
  c12_ = S.transpose() * e13 * S;
  s_ << rig.arm1.mass * rig.arm1.com.x(),
      rig.middle.mass * rig.middle.com.x() + rig.arm1.mass * rig.arm1.pivot.x() + rig.arm2.mass * rig.arm2.pivot.x(),
      rig.arm2.mass * rig.arm2.com.x();
  for (int i = 0; i < 2; ++i)
  {
    const auto it = rig.limits.find(rig.joint_names[i]);
    if (it == rig.limits.end())
      throw ModelError("rig has no limits for joint '" + rig.joint_names[i] + "'");
    limits_[i] = it->second;
  }
}

Mat3 RigDynamics::massMatrix(const Vec3& q) const
{
  return c0_ + c1_ * std::cos(q(kPsi1)) + c2_ * std::cos(q(kPsi2)) + c12_ * std::cos(q(kPsi1) - q(kPsi2));
}

void RigDynamics::compute(const Vec3& q, DynamicsData& d, bool second) const
{
  const double a = q(kPsi1), b = q(kPsi2);
  const double c1 = std::cos(a), c2 = std::cos(b), c12 = std::cos(a - b);
  const double s1 = std::sin(a), s2 = std::sin(b), s12 = std::sin(a - b);
  d.m = c0_ + c1_ * c1 + c2_ * c2 + c12_ * c12;
  d.dm[kPsi3].setZero();
  d.dm[kPsi1] = -c1_ * s1 - c12_ * s12;
  d.dm[kPsi2] = -c2_ * s2 + c12_ * s12;
  if (!second)
    return;
  for (int j = 0; j < 3; ++j)
  {
    d.ddm[kPsi3][j].setZero();
    d.ddm[j][kPsi3].setZero();
  }
  d.ddm[kPsi1][kPsi1] = -c1_ * c1 - c12_ * c12;
  d.ddm[kPsi1][kPsi2] = c12_ * c12;
  d.ddm[kPsi2][kPsi1] = d.ddm[kPsi1][kPsi2];
  d.ddm[kPsi2][kPsi2] = -c2_ * c2 - c12_ * c12;
}

double RigDynamics::kinetic(const Vec3& q, const Vec3& qd) const
{
  return 0.5 * qd.dot(massMatrix(q) * qd);
}

Vec3 RigDynamics::velocity(const Vec3& q, const Vec3& p) const
{
  return massMatrix(q).ldlt().solve(p);
}

Vec3 RigDynamics::coriolis(const Vec3& q, const Vec3& qd) const
{
  // c_k = sum_ij Gamma_kij qd_i qd_j with Gamma_kij = 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k)
  DynamicsData d;
  compute(q, d, false);
  const Mat3 mdot = qd(kPsi1) * d.dm[kPsi1] + qd(kPsi2) * d.dm[kPsi2];
  Vec3 c = mdot * qd;
  for (int k = 0; k < 3; ++k)
    c(k) -= 0.5 * qd.dot(d.dm[k] * qd);
  return c;
}

Eigen::Vector2d RigDynamics::armTorques(const Vec3& q, const Vec3& qd, const Eigen::Vector2d& arm_acc, double tau_free,
                                        Eigen::Vector2d* reduced_inertia) const
{
  const Mat3 m = massMatrix(q);
  const Vec3 c = coriolis(q, qd);
  // free joint's row: M_01 a1 + M_02 a2 + M_00 psi3'' + c_0 = tau_free
  const double psi3_dd =
      (tau_free - c(kPsi3) - m(kPsi3, kPsi1) * arm_acc(0) - m(kPsi3, kPsi2) * arm_acc(1)) / m(kPsi3, kPsi3);
  Eigen::Vector2d tau;
  for (int i = 0; i < 2; ++i)
  {
    const int r = i + 1;
    tau(i) = m(r, kPsi1) * arm_acc(0) + m(r, kPsi2) * arm_acc(1) + m(r, kPsi3) * psi3_dd + c(r);
    if (reduced_inertia)
      (*reduced_inertia)(i) = m(r, r) - m(r, kPsi3) * m(kPsi3, r) / m(kPsi3, kPsi3);
  }
  return tau;
}

}  // namespace skater_description
