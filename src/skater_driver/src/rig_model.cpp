// URDF → RigModel (urdfdom) and the pinned rig's Lagrangian dynamics (memo Prop. 2, App. C).
#include "skater_driver/rig_model.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <sstream>

namespace skater_driver
{
namespace
{
struct Body
{
  double mass = 0.0;
  Eigen::Vector2d com = Eigen::Vector2d::Zero();  // relative to the body's pivot, middle frame at home
  double izz = 0.0;                               // about the body's centre of mass
  Eigen::Vector2d pivot = Eigen::Vector2d::Zero();
};

double yawOf(const urdf::Rotation& r)
{
  double roll, pitch, yaw;
  r.getRPY(roll, pitch, yaw);
  return yaw;
}

void checkPlanar(const urdf::Pose& p, const std::string& what)
{
  double roll, pitch, yaw;
  p.rotation.getRPY(roll, pitch, yaw);
  if (std::abs(roll) > 1e-9 || std::abs(pitch) > 1e-9)
    throw ModelError(what + ": origin is tilted out of the plane (roll/pitch must be 0)");
}

// Lump a link and every link fixed to it; frame: the link's own, rotated by `yaw0` and shifted
// by `p0` (2D). Accumulates mass-weighted sums.
void lump(const urdf::ModelInterface& model, const std::string& name, double yaw0, const Eigen::Vector2d& p0,
          double& mass, Eigen::Vector2d& first_moment, double& second_moment_about_origin)
{
  auto link = model.getLink(name);
  if (!link) throw ModelError("link '" + name + "' is missing");
  const Eigen::Rotation2Dd R(yaw0);
  if (link->inertial)
  {
    const double m = link->inertial->mass;
    if (!(std::isfinite(m) && m > 0.0))
      throw ModelError("link '" + name + "': <mass value=\"" + std::to_string(m) + "\"> must be > 0 and finite");
    checkPlanar(link->inertial->origin, "link '" + name + "' <inertial>");
    const auto& o = link->inertial->origin.position;
    const Eigen::Vector2d c = p0 + R * Eigen::Vector2d(o.x, o.y);
    mass += m;
    first_moment += m * c;
    second_moment_about_origin += link->inertial->izz + m * c.squaredNorm();
  }
  for (const auto& j : link->child_joints)
  {
    if (j->type != urdf::Joint::FIXED) continue;
    checkPlanar(j->parent_to_joint_origin_transform, "joint '" + j->name + "'");
    const auto& o = j->parent_to_joint_origin_transform.position;
    lump(model, j->child_link_name, yaw0 + yawOf(j->parent_to_joint_origin_transform.rotation),
         p0 + R * Eigen::Vector2d(o.x, o.y), mass, first_moment, second_moment_about_origin);
  }
}

Body planarBody(const urdf::ModelInterface& model, const std::string& link, double yaw, const Eigen::Vector2d& pivot)
{
  double m = 0.0, j0 = 0.0;
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  lump(model, link, yaw, Eigen::Vector2d::Zero(), m, f, j0);
  if (m <= 0.0) throw ModelError("link '" + link + "': no <inertial> on it or on links fixed to it");
  Body b;
  b.mass = m;
  b.com = f / m;
  b.izz = j0 - m * b.com.squaredNorm();
  b.pivot = pivot;
  return b;
}

urdf::JointConstSharedPtr joint(const urdf::ModelInterface& model, const std::string& name)
{
  auto j = model.getJoint(name);
  if (!j) throw ModelError("joint '" + name + "' is missing from the robot description");
  if (std::abs(j->axis.z - 1.0) > 1e-9)
    throw ModelError("joint '" + name + "': <axis> must be 0 0 1");
  return j;
}
}  // namespace

RigModel RigModel::fromUrdfString(const std::string& xml)
{
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw ModelError("robot description does not parse as URDF");
  auto jf = joint(*model, "free_joint");
  if (jf->type != urdf::Joint::CONTINUOUS && jf->type != urdf::Joint::REVOLUTE)
    throw ModelError("joint 'free_joint' must be continuous or revolute");
  const std::string middle = jf->child_link_name;
  RigModel r;
  Body arms[2];
  const char* names[2] = { "arm1_joint", "arm2_joint" };
  for (int i = 0; i < 2; ++i)
  {
    auto j = joint(*model, names[i]);
    if (j->type != urdf::Joint::REVOLUTE) throw ModelError(std::string("joint '") + names[i] + "' must be revolute");
    if (j->parent_link_name != middle)
      throw ModelError(std::string("joint '") + names[i] + "': parent is '" + j->parent_link_name +
                       "' but must be '" + middle + "'");
    if (!j->limits) throw ModelError(std::string("joint '") + names[i] + "': <limit> is missing");
    JointLimit& l = r.limits[i];
    l.lower = j->limits->lower;
    l.upper = j->limits->upper;
    l.velocity = j->limits->velocity;
    l.effort = j->limits->effort;
    if (!(0.0 < l.lower && l.lower < l.upper && l.upper < 2.0 * M_PI))
      throw ModelError(std::string("joint '") + names[i] + "': <limit lower=" + std::to_string(l.lower) +
                       " upper=" + std::to_string(l.upper) + "> must satisfy 0 < lower < upper < 2 pi");
    if (!(l.velocity > 0.0 && l.effort > 0.0))
      throw ModelError(std::string("joint '") + names[i] + "': <limit velocity/effort> must be > 0");
    checkPlanar(j->parent_to_joint_origin_transform, std::string("joint '") + names[i] + "'");
    const auto& o = j->parent_to_joint_origin_transform.position;
    arms[i] = planarBody(*model, j->child_link_name, yawOf(j->parent_to_joint_origin_transform.rotation),
                         Eigen::Vector2d(o.x, o.y));
  }
  const Body mid = planarBody(*model, middle, 0.0, Eigen::Vector2d::Zero());
  if (jf->dynamics)
  {
    r.free_friction = jf->dynamics->friction;
    r.free_damping = jf->dynamics->damping;
  }
  // pinned k_ij (skater_description doc/model.md; same formulas as model.inertia_coefficients)
  const Body& b1 = arms[0];
  const Body& b3 = arms[1];
  r.k11 = b1.izz + b1.mass * b1.com.squaredNorm();
  r.k12 = b1.mass * b1.pivot.dot(b1.com);
  r.k13 = 0.0;
  r.k22 = mid.izz + mid.mass * mid.com.squaredNorm() + b1.mass * b1.pivot.squaredNorm() +
          b3.mass * b3.pivot.squaredNorm();
  r.k23 = b3.mass * b3.pivot.dot(b3.com);
  r.k33 = b3.izz + b3.mass * b3.com.squaredNorm();
  return r;
}

RigModel RigModel::fromUrdfFile(const std::string& path)
{
  std::ifstream f(path);
  if (!f) throw ModelError("cannot read URDF file '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return fromUrdfString(ss.str());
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
