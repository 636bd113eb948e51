// URDF → RigModel (via skater_description_model) and the pinned rig's Lagrangian dynamics (memo Prop. 2, App. C).
#include "skater_driver/rig_model.h"

#include <skater_description/planar_model.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <sstream>

namespace skater_driver
{
RigModel RigModel::fromUrdfString(const std::string& xml)
{
  // skater_description::loadRig treats text starting with '<' as XML
  const std::size_t first = xml.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || xml[first] != '<') throw ModelError("robot description is not URDF XML");
  return fromRig(xml);
}

RigModel RigModel::fromUrdfFile(const std::string& path)
{
  std::ifstream f(path);
  if (!f) throw ModelError("cannot read URDF file '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return fromUrdfString(ss.str());
}

RigModel RigModel::fromRig(const std::string& urdf)
{
  namespace sd = skater_description;
  sd::Rig rig;
  try
  {
    rig = sd::loadRig(urdf);
  }
  catch (const sd::ModelError& e)
  {
    throw ModelError(e.what());
  }
  const sd::KCoefficients k = sd::inertiaCoefficients(rig, sd::InertiaMode::kPinned);
  RigModel r;
  r.k11 = k.k11;
  r.k12 = k.k12;
  r.k13 = k.k13;
  r.k22 = k.k22;
  r.k23 = k.k23;
  r.k33 = k.k33;
  const char* names[2] = { sd::kArm1Joint, sd::kArm2Joint };
  for (int i = 0; i < 2; ++i)
  {
    const sd::JointLimits& l = rig.limits.at(names[i]);
    r.limits[i] = { l.lower, l.upper, l.velocity, l.effort };
  }
  r.free_friction = rig.free_joint.friction;
  r.free_damping = rig.free_joint.damping;
  return r;
}

namespace
{
// theta = T q, q = (psi1, psi2, psi3): theta1 = psi1 + psi3, theta2 = psi3, theta3 = psi2 + psi3.
const Mat3& tMatrix()
{
  static const Mat3 t = (Mat3() << 1, 0, 1, 0, 0, 1, 0, 1, 1).finished();
  return t;
}
}  // namespace

Mat3 RigDynamics::massMatrixTheta(double psi1, double psi2) const
{
  const double m12 = m_.k12 * std::cos(psi1);
  const double m23 = m_.k23 * std::cos(psi2);
  const double m13 = m_.k13 * std::cos(psi1 - psi2);
  Mat3 m;
  m << m_.k11, m12, m13, m12, m_.k22, m23, m13, m23, m_.k33;
  return m;
}

Mat3 RigDynamics::massMatrix(const Vec3& q) const
{
  const Mat3& t = tMatrix();
  return t.transpose() * massMatrixTheta(q(0), q(1)) * t;
}

Mat3 RigDynamics::dMassMatrix(const Vec3& q, int k) const
{
  Mat3 d = Mat3::Zero();
  const double s1 = std::sin(q(0)), s2 = std::sin(q(1)), s12 = std::sin(q(0) - q(1));
  if (k == 0)
  {
    d(0, 1) = d(1, 0) = -m_.k12 * s1;
    d(0, 2) = d(2, 0) = -m_.k13 * s12;
  }
  else if (k == 1)
  {
    d(1, 2) = d(2, 1) = -m_.k23 * s2;
    d(0, 2) = d(2, 0) = m_.k13 * s12;
  }
  const Mat3& t = tMatrix();
  return t.transpose() * d * t;
}

Vec3 RigDynamics::coriolis(const Vec3& q, const Vec3& qd) const
{
  // c_k = sum_ij Gamma_kij qd_i qd_j, Gamma_kij = 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k)
  // = (sum_i qd_i dM/dq_i) qd - 1/2 [qd' dM/dq_k qd]_k
  const Mat3 d0 = dMassMatrix(q, 0), d1 = dMassMatrix(q, 1);
  const Mat3 mdot = qd(0) * d0 + qd(1) * d1;
  Vec3 c = mdot * qd;
  c(0) -= 0.5 * qd.dot(d0 * qd);
  c(1) -= 0.5 * qd.dot(d1 * qd);
  return c;
}

double RigDynamics::kineticEnergy(const Vec3& q, const Vec3& qd) const
{
  return 0.5 * qd.dot(massMatrix(q) * qd);
}

Eigen::Vector2d RigDynamics::armTorques(const Vec3& q, const Vec3& qd, const Eigen::Vector2d& qdd_arm,
                                        double tau_free, Eigen::Vector2d* reduced_inertia_diag) const
{
  const Mat3 m = massMatrix(q);
  const Vec3 c = coriolis(q, qd);
  // third row: M_31 a1 + M_32 a2 + M_33 psi3_dd + c_3 = tau_free
  const double psi3_dd = (tau_free - c(2) - m(2, 0) * qdd_arm(0) - m(2, 1) * qdd_arm(1)) / m(2, 2);
  Eigen::Vector2d tau;
  for (int i = 0; i < 2; ++i)
    tau(i) = m(i, 0) * qdd_arm(0) + m(i, 1) * qdd_arm(1) + m(i, 2) * psi3_dd + c(i);
  if (reduced_inertia_diag)
    for (int i = 0; i < 2; ++i)
      (*reduced_inertia_diag)(i) = m(i, i) - m(i, 2) * m(2, i) / m(2, 2);
  return tau;
}

}  // namespace skater_driver
