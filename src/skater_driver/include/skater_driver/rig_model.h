// The rig's physical parameters as the driver needs them, read from the URDF (the one home of
// masses, lengths and limits) with skater_description's C++ model (urdfdom), and the arm dynamics used for the feed-forward.
//
// Memo Prop. 2 (eq. 2.5) / App. C: in the absolute angles theta = (theta1, theta2, theta3) the
// mass matrix is M_ii = k_ii, M_12 = k12 cos(psi1), M_23 = k23 cos(psi2), M_13 = k13 cos(psi1-psi2)
// (T = 1/2 theta_dot' M theta_dot). The rig is pinned at the free joint, so k13 = 0 and the k_ij
// are those of skater_description.model.inertia_coefficients(rig, "pinned").
#pragma once

#include <Eigen/Core>

#include <array>
#include <stdexcept>
#include <string>

namespace skater_driver
{
/// Limits of one arm joint, from the URDF <limit>.
struct JointLimit
{
  double lower = 0.0;     ///< [rad]
  double upper = 0.0;     ///< [rad]
  double velocity = 0.0;  ///< [rad/s]
  double effort = 0.0;    ///< [N m]
};

/// Error while reading the robot description; the message names the element.
class ModelError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The rig's constants: k_ij (pinned) and the arm joint limits.
struct RigModel
{
  double k11 = 0, k12 = 0, k13 = 0, k22 = 0, k23 = 0, k33 = 0;  ///< [kg m^2]
  std::array<JointLimit, 2> limits;  ///< arm1_joint, arm2_joint
  double free_friction = 0.0;        ///< free joint Coulomb torque [N m] (URDF <dynamics friction>)
  double free_damping = 0.0;         ///< free joint viscous coefficient [N m s/rad]

  /// Parse a URDF given as XML text.
  /// @throw ModelError naming the missing/bad joint or link.
  static RigModel fromUrdfString(const std::string& xml);
  /// Parse a URDF file. @throw ModelError.
  static RigModel fromUrdfFile(const std::string& path);

private:
  /// Via skater_description::loadRig / inertiaCoefficients (the workspace's one URDF model).
  static RigModel fromRig(const std::string& urdf_xml);
};

/// q = (psi1, psi2, psi3): the two arm angles and the free joint (body heading).
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Lagrangian dynamics of the pinned rig in q = (psi1, psi2, psi3):  M(q) qdd + c(q, qd) = tau,
/// tau = (motor torque 1, motor torque 2, free-joint torque). No allocation; RT-safe.
class RigDynamics
{
public:
  explicit RigDynamics(const RigModel& m) : m_(m) {}

  /// Mass matrix in theta (absolute angles), Prop. 2.
  Mat3 massMatrixTheta(double psi1, double psi2) const;
  /// Mass matrix in q: M_q = T' M_theta T with theta = T q.
  Mat3 massMatrix(const Vec3& q) const;
  /// Coriolis/centripetal vector c(q, qd) = C(q, qd) qd from the Christoffel symbols of M_q.
  Vec3 coriolis(const Vec3& q, const Vec3& qd) const;
  /// Kinetic energy 1/2 qd' M_q qd [J].
  double kineticEnergy(const Vec3& q, const Vec3& qd) const;

  /// Motor torques [N m] that give arm accelerations `qdd_arm` with the free joint undriven
  /// (its torque `tau_free`, 0 for the ideal rig): psi3_dd is eliminated from the third row.
  /// Also returns the reduced (locked-momentum) arm inertia M_aa - M_a3 M_3a / M_33 diagonal.
  Eigen::Vector2d armTorques(const Vec3& q, const Vec3& qd, const Eigen::Vector2d& qdd_arm, double tau_free,
                             Eigen::Vector2d* reduced_inertia_diag = nullptr) const;

  const RigModel& model() const { return m_; }

private:
  /// dM_q/dq_k for k = 0 (psi1), 1 (psi2); dM/dpsi3 = 0.
  Mat3 dMassMatrix(const Vec3& q, int k) const;
  RigModel m_;
};

}  // namespace skater_driver
