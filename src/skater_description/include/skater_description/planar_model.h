// The planar skater's three bodies and inertia coefficients k_ij read from its URDF with urdfdom:
// the C++ twin of the Python library skater_description.model (same lumping of fixed links,
// same pinned/free formulas, same validation messages; doc/model.md derives them).
//
// Walsh & Sastry, UCB/ERL M91/35, Prop. 2 (eq. 2.5) and App. C: with the k_ij,
//   a1 = k11 + k12 cos(psi1) + k13 cos(psi1 - psi2)
//   a2 = k12 cos(psi1) + k22 + k23 cos(psi2)
//   a3 = k13 cos(psi1 - psi2) + k23 cos(psi2) + k33
//   b1 = -a1 / (a1 + a2 + a3),  b2 = -a3 / (a1 + a2 + a3),   dpsi3/dt = b1 u1 + b2 u2
// and the mass matrix in absolute angles theta = (theta1, theta2, theta3): M_ii = k_ii,
// M_12 = k12 cos(psi1), M_23 = k23 cos(psi2), M_13 = k13 cos(psi1 - psi2), T = 1/2 th'^T M th'.
#pragma once

#include <Eigen/Core>

#include <array>
#include <map>
#include <stdexcept>
#include <string>

namespace skater_description
{
/// Joint names of the rig (URDF): free joint = psi3, arm1 = psi1 (body 1), arm2 = psi2 (body 3).
constexpr const char* kFreeJoint = "free_joint";
constexpr const char* kArm1Joint = "arm1_joint";
constexpr const char* kArm2Joint = "arm2_joint";

/// A robot description that the planar skater model cannot use; the message names the element.
class ModelError : public std::invalid_argument
{
public:
  explicit ModelError(const std::string& what) : std::invalid_argument(what)
  {
  }
};

/// One rigid body lumped over its fixed-joint children; planar vectors in the middle body's frame
/// at the home configuration.
struct PlanarBody
{
  std::string name;
  double mass = 0.0;                                ///< [kg]
  Eigen::Vector2d com = Eigen::Vector2d::Zero();    ///< centre of mass from the body's pivot [m]
  double izz = 0.0;                                 ///< inertia about its own com, vertical [kg m^2]
  Eigen::Vector2d pivot = Eigen::Vector2d::Zero();  ///< pivot in the middle frame [m]
};

struct JointLimits
{
  double lower = 0.0;     ///< [rad]
  double upper = 0.0;     ///< [rad]
  double velocity = 0.0;  ///< [rad/s]
  double effort = 0.0;    ///< [N m]
};

struct FreeJointDynamics
{
  double friction = 0.0;  ///< Coulomb torque [N m]
  double damping = 0.0;   ///< viscous coefficient [N m s/rad]
};

/// The three planar bodies and the joint data of the skater, from a URDF.
struct Rig
{
  PlanarBody arm1;                            ///< body 1
  PlanarBody middle;                          ///< body 2 (pivot = the free joint, at the origin)
  PlanarBody arm2;                            ///< body 3
  std::map<std::string, JointLimits> limits;  ///< keyed by arm joint name
  FreeJointDynamics free_joint;
  double free_joint_z = 0.0;  ///< height of the free joint's origin above its parent link's frame [m] (tf only)
  std::array<std::string, 3> joint_names{ { kArm1Joint, kArm2Joint, kFreeJoint } };

  /// Total mass [kg].
  double totalMass() const
  {
    return arm1.mass + middle.mass + arm2.mass;
  }
};

/// Pinned on the free joint (the rig) or floating freely in the plane with zero linear momentum.
enum class InertiaMode
{
  kPinned,
  kFree
};

/// "pinned" / "free" -> InertiaMode. @throw ModelError naming the bad value.
InertiaMode parseInertiaMode(const std::string& mode);
/// InertiaMode -> "pinned" / "free".
std::string toString(InertiaMode mode);

/// The memo's k_ij [kg m^2] (Prop. 2) and the functions of shape built from them.
struct KCoefficients
{
  double k11 = 0.0, k12 = 0.0, k13 = 0.0, k22 = 0.0, k23 = 0.0, k33 = 0.0;
  std::string source;

  /// (a1, a2, a3) of Prop. 2 [kg m^2] at shape (psi1, psi2) [rad].
  std::array<double, 3> a(double psi1, double psi2) const;
  /// (b1, b2) of Prop. 2, eq. 2.5 (dimensionless): dpsi3/dt = b1 u1 + b2 u2.
  std::array<double, 2> b(double psi1, double psi2) const;
  /// 3x3 mass matrix in (theta1, theta2, theta3) [kg m^2]: T = 1/2 theta_dot' M theta_dot.
  Eigen::Matrix3d massMatrix(double psi1, double psi2) const;
};

/// Parse a URDF (a file path or the XML text itself) into the planar skater's bodies.
/// @param urdf a path, or XML text when it starts with '<'
/// @param joint_names (arm1, arm2, free) joint names
/// @throw ModelError naming the element: unparsable XML, missing joint, wrong joint type or axis,
///        non-positive mass, inertia not positive definite or not physical, joint limits outside
///        (0, 2 pi), negative free-joint dynamics, a centre of mass off the home x axis.
Rig loadRig(const std::string& urdf,
            const std::array<std::string, 3>& joint_names = { { kArm1Joint, kArm2Joint, kFreeJoint } });

/// The k_ij of Prop. 2 for the rig pinned on its free joint or floating freely (formulas in
/// the implementation and doc/model.md; identical to skater_description.model).
KCoefficients inertiaCoefficients(const Rig& rig, InertiaMode mode = InertiaMode::kPinned);

}  // namespace skater_description
