// urdfdom -> planar skater bodies and k_ij; mirrors skater_description/model.py line by line
// (lumping of fixed links, pinned/free formulas, validation and its messages).
#include "skater_description/planar_model.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

namespace skater_description
{
namespace
{
constexpr double kCollinearTol = 1e-9;  // [m] App. C: all centres of mass on the x axis at home

/// Python's repr() of a float (shortest round-trip form), so messages match model.py.
std::string pyFloat(double v)
{
  if (std::isnan(v))
    return "nan";
  if (std::isinf(v))
    return v > 0 ? "inf" : "-inf";
  char buf[64];
  for (int prec = 1; prec <= 17; ++prec)
  {
    std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v)
      break;
  }
  std::string s(buf);
  // Python uses exponent form outside [1e-4, 1e16) and always a ".0" on integral values.
  const auto e = s.find('e');
  if (e != std::string::npos)
  {
    std::string mant = s.substr(0, e);
    int ex = std::atoi(s.c_str() + e + 1);
    char eb[16];
    std::snprintf(eb, sizeof(eb), "e%c%02d", ex < 0 ? '-' : '+', std::abs(ex));
    return mant + eb;
  }
  if (s.find('.') == std::string::npos)
    s += ".0";
  return s;
}

std::string pyList(const Eigen::Vector3d& v)
{
  return "[" + pyFloat(v[0]) + ", " + pyFloat(v[1]) + ", " + pyFloat(v[2]) + "]";
}

/// 3 significant digits like Python's "{:.3g}".
std::string g3(double v)
{
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

Eigen::Matrix3d rotation(const urdf::Rotation& r)
{
  Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  if (q.norm() == 0.0)
    return Eigen::Matrix3d::Identity();
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d position(const urdf::Vector3& v)
{
  return Eigen::Vector3d(v.x, v.y, v.z);
}

std::string jointTypeName(int type)
{
  switch (type)
  {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

struct Inertial
{
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// (mass, com in link frame, inertia about com in link frame); validated as model._link_inertial.
Inertial linkInertial(const urdf::Link& link)
{
  Inertial out;
  if (!link.inertial)
    return out;
  const auto& ine = *link.inertial;
  const double m = ine.mass;
  if (!std::isfinite(m) || m <= 0.0)
    throw ModelError("link '" + link.name + "': <mass value=\"" + pyFloat(ine.mass) + "\"> must be > 0 and finite");
  Eigen::Matrix3d I;
  I << ine.ixx, ine.ixy, ine.ixz, ine.ixy, ine.iyy, ine.iyz, ine.ixz, ine.iyz, ine.izz;
  if (!I.allFinite())
    throw ModelError("link '" + link.name + "': <inertia> has a non-finite entry");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  if (ev.minCoeff() <= 0.0)
    throw ModelError("link '" + link.name + "': <inertia> is not positive definite (eigenvalues " + pyList(ev) + ")");
  if (ev[0] + ev[1] < ev[2] * (1 - 1e-12))
    throw ModelError("link '" + link.name + "': <inertia> violates the triangle inequality " + "(principal moments " +
                     pyList(ev) + "): no physical body has it");
  const Eigen::Matrix3d R = rotation(ine.origin.rotation);
  out.mass = m;
  out.com = position(ine.origin.position);
  out.inertia = R * I * R.transpose();
  return out;
}

/// Mass, com and inertia (about com) of a link plus all links fixed to it, in its frame.
Inertial lump(const urdf::ModelInterface& robot, const std::string& link_name)
{
  std::vector<Inertial> parts;
  std::function<void(const urdf::Link&, const Eigen::Matrix3d&, const Eigen::Vector3d&)> visit =
      [&](const urdf::Link& link, const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
        Inertial li = linkInertial(link);
        if (li.mass > 0)
        {
          Inertial w;
          w.mass = li.mass;
          w.com = R * li.com + p;
          w.inertia = R * li.inertia * R.transpose();
          parts.push_back(w);
        }
        for (const auto& j : link.child_joints)
        {
          if (j->type != urdf::Joint::FIXED)
            continue;
          auto child = robot.getLink(j->child_link_name);
          if (!child)
            continue;
          const Eigen::Matrix3d Rj = rotation(j->parent_to_joint_origin_transform.rotation);
          const Eigen::Vector3d xyz = position(j->parent_to_joint_origin_transform.position);
          visit(*child, R * Rj, R * xyz + p);
        }
      };
  auto link = robot.getLink(link_name);
  if (!link)
    throw ModelError("link '" + link_name + "' is missing from the robot description");
  visit(*link, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  if (parts.empty())
    throw ModelError("link '" + link_name + "': no <inertial> on it or on links fixed to it");
  Inertial out;
  for (const auto& q : parts)
  {
    out.mass += q.mass;
    out.com += q.mass * q.com;
  }
  out.com /= out.mass;
  for (const auto& q : parts)
  {
    const Eigen::Vector3d d = q.com - out.com;
    out.inertia += q.inertia + q.mass * (d.dot(d) * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

urdf::JointConstSharedPtr joint(const urdf::ModelInterface& robot, const std::string& name,
                                const std::vector<int>& kinds)
{
  auto j = robot.getJoint(name);
  if (!j)
    throw ModelError("joint '" + name + "' is missing from the robot description");
  bool ok = false;
  for (int k : kinds)
    ok = ok || j->type == k;
  if (!ok)
  {
    std::string need;
    for (size_t i = 0; i < kinds.size(); ++i)
      need += (i ? " or " : "") + jointTypeName(kinds[i]);
    throw ModelError("joint '" + name + "': type '" + jointTypeName(j->type) + "' but the skater needs " + need);
  }
  const Eigen::Vector3d axis = position(j->axis);
  if ((axis - Eigen::Vector3d(0, 0, 1)).norm() > 1e-9)
    throw ModelError("joint '" + name + "': <axis xyz=\"" + pyFloat(axis[0]) + " " + pyFloat(axis[1]) + " " +
                     pyFloat(axis[2]) + "\"> must be 0 0 1");
  return j;
}

PlanarBody planar(const urdf::ModelInterface& robot, const std::string& name, const Eigen::Matrix3d& R,
                  const Eigen::Vector3d& pivot)
{
  const Inertial l = lump(robot, name);
  PlanarBody b;
  b.name = name;
  b.mass = l.mass;
  b.com = (R * l.com).head<2>();
  b.izz = (R * l.inertia * R.transpose())(2, 2);
  b.pivot = pivot.head<2>();
  return b;
}

}  // namespace

InertiaMode parseInertiaMode(const std::string& mode)
{
  if (mode == "pinned")
    return InertiaMode::kPinned;
  if (mode == "free")
    return InertiaMode::kFree;
  throw ModelError("inertia mode '" + mode + "' unknown; use one of ('pinned', 'free')");
}

std::string toString(InertiaMode mode)
{
  return mode == InertiaMode::kPinned ? "pinned" : "free";
}

std::array<double, 3> KCoefficients::a(double psi1, double psi2) const
{
  const double c1 = std::cos(psi1), c2 = std::cos(psi2), c12 = std::cos(psi1 - psi2);
  return { { k11 + k12 * c1 + k13 * c12, k12 * c1 + k22 + k23 * c2, k13 * c12 + k23 * c2 + k33 } };
}

std::array<double, 2> KCoefficients::b(double psi1, double psi2) const
{
  const auto av = a(psi1, psi2);
  const double v = 1.0 / (av[0] + av[1] + av[2]);
  return { { -av[0] * v, -av[2] * v } };
}

Eigen::Matrix3d KCoefficients::massMatrix(double psi1, double psi2) const
{
  const double m12 = k12 * std::cos(psi1), m23 = k23 * std::cos(psi2), m13 = k13 * std::cos(psi1 - psi2);
  Eigen::Matrix3d M;
  M << k11, m12, m13, m12, k22, m23, m13, m23, k33;
  return M;
}

Rig loadRig(const std::string& urdf, const std::array<std::string, 3>& joint_names)
{
  std::string text = urdf;
  const auto first = urdf.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || urdf[first] != '<')
  {
    std::ifstream f(urdf);
    if (!f)
      throw ModelError("robot description file '" + urdf + "' cannot be read");
    std::stringstream ss;
    ss << f.rdbuf();
    text = ss.str();
  }
  urdf::ModelInterfaceSharedPtr robot;
  try
  {
    robot = urdf::parseURDF(text);
  }
  catch (const std::exception& e)
  {
    throw ModelError(std::string("robot description does not parse as URDF: ") + e.what());
  }
  if (!robot)
    throw ModelError("robot description does not parse as URDF: urdfdom rejected it (see its log)");

  const std::string &arm1_name = joint_names[0], &arm2_name = joint_names[1], &free_name = joint_names[2];
  auto jf = joint(*robot, free_name, { urdf::Joint::CONTINUOUS, urdf::Joint::REVOLUTE });
  std::array<urdf::JointConstSharedPtr, 2> ja{ { joint(*robot, arm1_name, { urdf::Joint::REVOLUTE }),
                                                 joint(*robot, arm2_name, { urdf::Joint::REVOLUTE }) } };
  const std::string middle = jf->child_link_name;
  for (const auto& j : ja)
    if (j->parent_link_name != middle)
      throw ModelError("joint '" + j->name + "': parent is '" + j->parent_link_name + "' but must be '" + middle + "'");

  Rig rig;
  rig.joint_names = joint_names;
  for (const auto& j : ja)
  {
    if (!j->limits)
      throw ModelError("joint '" + j->name + "': <limit> is missing");
    const double lo = j->limits->lower, hi = j->limits->upper;
    if (!(0.0 < lo && lo < hi && hi < 2.0 * M_PI))
      throw ModelError("joint '" + j->name + "': <limit lower=\"" + pyFloat(lo) + "\" upper=\"" + pyFloat(hi) +
                       "\"> must satisfy 0 < lower < upper < 2 pi (the memo's angles from the folded home)");
    if (!(j->limits->velocity > 0.0 && j->limits->effort > 0.0))
      throw ModelError("joint '" + j->name + "': <limit velocity/effort> must be > 0");
    rig.limits[j->name] = JointLimits{ lo, hi, j->limits->velocity, j->limits->effort };
  }
  const double fr = jf->dynamics ? jf->dynamics->friction : 0.0;
  const double da = jf->dynamics ? jf->dynamics->damping : 0.0;
  if (!(fr >= 0.0 && da >= 0.0 && std::isfinite(fr) && std::isfinite(da)))
    throw ModelError("joint '" + free_name + "': <dynamics friction=\"" + pyFloat(fr) + "\" damping=\"" + pyFloat(da) +
                     "\"> must be >= 0");
  rig.free_joint = FreeJointDynamics{ fr, da };
  rig.free_joint_z = jf->parent_to_joint_origin_transform.position.z;

  rig.middle = planar(*robot, middle, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  std::array<PlanarBody, 2> arms;
  for (int i = 0; i < 2; ++i)
  {
    const auto& tf = ja[i]->parent_to_joint_origin_transform;
    const Eigen::Matrix3d R = rotation(tf.rotation);
    if (std::abs(R(2, 2) - 1.0) > 1e-9)
      throw ModelError("joint '" + ja[i]->name + "': origin is tilted out of the plane (roll/pitch must be 0)");
    const Eigen::Vector3d xyz = position(tf.position);
    arms[i] = planar(*robot, ja[i]->child_link_name, R, xyz);
  }
  rig.arm1 = arms[0];
  rig.arm2 = arms[1];
  for (const PlanarBody* b : { &rig.middle, &rig.arm1, &rig.arm2 })
  {
    const std::pair<const char*, const Eigen::Vector2d*> items[2] = { { "centre of mass", &b->com },
                                                                      { "pivot", &b->pivot } };
    for (const auto& it : items)
      if (std::abs((*it.second)[1]) > kCollinearTol)
        throw ModelError("link '" + b->name + "': " + it.first + " at y = " + g3((*it.second)[1]) +
                         " m off the home x axis; the planar model (memo App. C) needs every centre of mass on it "
                         "at home");
  }
  return rig;
}

KCoefficients inertiaCoefficients(const Rig& rig, InertiaMode mode)
{
  const PlanarBody &b1 = rig.arm1, &b2 = rig.middle, &b3 = rig.arm2;
  const Eigen::Vector2d &r1 = b1.pivot, &r3 = b3.pivot, &d1 = b1.com, &d3 = b3.com, &c2 = b2.com;
  const double m1 = b1.mass, m2 = b2.mass, m3 = b3.mass;
  KCoefficients k;
  if (mode == InertiaMode::kPinned)
  {
    // T = 1/2 sum_i (I_i th_i'^2 + m_i |x_i'|^2), body 2 turning about the pivot (doc/model.md)
    k.k11 = b1.izz + m1 * d1.dot(d1);
    k.k12 = m1 * r1.dot(d1);
    k.k13 = 0.0;
    k.k22 = b2.izz + m2 * c2.dot(c2) + m1 * r1.dot(r1) + m3 * r3.dot(r3);
    k.k23 = m3 * r3.dot(d3);
    k.k33 = b3.izz + m3 * d3.dot(d3);
    k.source = "urdf:pinned";
    return k;
  }
  // zero linear momentum, reduced masses eps_ij = m_i m_j / m (memo App. A), z = r1 - r3 (eq. 2.2)
  const double m = m1 + m2 + m3;
  const double e12 = m1 * m2 / m, e13 = m1 * m3 / m, e23 = m2 * m3 / m;
  const Eigen::Vector2d z = r1 - r3;
  k.k11 = b1.izz + (e12 + e13) * d1.dot(d1);
  k.k12 = d1.dot(e12 * (r1 - c2) + e13 * z);
  k.k13 = -e13 * d1.dot(d3);
  k.k22 = b2.izz + e12 * (r1 - c2).dot(r1 - c2) + e23 * (r3 - c2).dot(r3 - c2) + e13 * z.dot(z);
  k.k23 = d3.dot(e23 * (r3 - c2) - e13 * z);
  k.k33 = b3.izz + (e23 + e13) * d3.dot(d3);
  k.source = "urdf:free";
  return k;
}

}  // namespace skater_description
