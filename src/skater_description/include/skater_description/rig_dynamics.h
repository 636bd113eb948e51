// The planar skater's Lagrangian kinetic energy, its derivatives and the arm torques: the one
// C++ implementation of the mass matrix, used by the simulator (skater_sim::Physics) and the
// driver (its feed-forward). Constants (RigDynamics, built once) are kept apart from the
// preallocated per-call workspace (DynamicsData), as pinocchio keeps Model apart from Data.
//
// Coordinates, everywhere in the workspace's C++: q = (psi3, psi1, psi2) (memo Prop. 2:
// psi3 = theta2 the middle body's heading, psi1 = theta1 - theta2, psi2 = theta3 - theta2), so
// theta = S q with S = [[1,1,0],[1,0,0],[1,0,1]], and
//   T(q, q') = 1/2 q'^T Mq(psi1, psi2) q',   Mq = S^T M_theta S,
// M_theta from the k_ij (Prop. 2, eq. 2.5; planar_model.h). Mq depends on the shape only, so
// psi3 is cyclic and p_psi3 = (Mq q')_0 is the angular momentum about the pivot.
// Rotor inertia J_r (direct drive): the URDF lumps each motor, rotor included, into the middle
// body; the rotor turns with its arm (theta1, theta3), so J_r moves from k22 to k11 and k33
// (k11 += J_r, k33 += J_r, k22 -= 2 J_r; the pivots are on the rotors' axes, so no k_ij else
// changes). doc/model.md, "Rotor inertia".
#pragma once

#include "skater_description/planar_model.h"

#include <Eigen/Core>

#include <array>

namespace skater_description
{
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Index of each coordinate in q.
constexpr int kPsi3 = 0;
constexpr int kPsi1 = 1;
constexpr int kPsi2 = 2;

/// Per-call workspace of RigDynamics::compute (no allocation).
struct DynamicsData
{
  Mat3 m = Mat3::Zero();                   ///< Mq [kg m^2]
  std::array<Mat3, 3> dm;                  ///< dMq/dq_j
  std::array<std::array<Mat3, 3>, 3> ddm;  ///< d2Mq/dq_j dq_k (symmetric in j, k)
};

/// The rig's kinetic energy in q = (psi3, psi1, psi2): constants only, thread-safe, RT-safe.
class RigDynamics
{
public:
  /// @param rig the bodies and limits (loadRig)
  /// @param mode pinned on the free joint (the rig) or free-floating
  /// @param rotor_inertia each arm motor's rotor inertia about its axis [kg m^2] (0: the memo's model)
  /// @throw ModelError if the rig lacks the arm joints' limits or rotor_inertia is negative.
  explicit RigDynamics(const Rig& rig, InertiaMode mode = InertiaMode::kPinned, double rotor_inertia = 0.0);

  /// Mq(q) [kg m^2].
  Mat3 massMatrix(const Vec3& q) const;
  /// Mq, dMq and (second = true) d2Mq in one evaluation of the trigonometry.
  void compute(const Vec3& q, DynamicsData& d, bool second) const;
  /// Kinetic energy 1/2 q'^T Mq q' [J].
  double kinetic(const Vec3& q, const Vec3& qd) const;
  /// Velocity from momentum: q' = Mq^-1 p.
  Vec3 velocity(const Vec3& q, const Vec3& p) const;
  /// Coriolis/centripetal vector c(q, q') = (sum_i q'_i dM/dq_i) q' - 1/2 [q'^T dM/dq_k q']_k,
  /// so that M q'' + c = generalized force.
  Vec3 coriolis(const Vec3& q, const Vec3& qd) const;

  /// Motor torques [N m] giving arm accelerations (psi1'', psi2'') = arm_acc with the free joint
  /// carrying only tau_free (0 for the ideal rig): psi3'' is eliminated with the free joint's
  /// row of M q'' + c = tau. Also the reduced (locked-momentum) arm inertias
  /// M_aa - M_a0 M_0a / M_00 [kg m^2] when `reduced_inertia` is given.
  Eigen::Vector2d armTorques(const Vec3& q, const Vec3& qd, const Eigen::Vector2d& arm_acc, double tau_free,
                             Eigen::Vector2d* reduced_inertia = nullptr) const;

  /// The k_ij in use, rotor included [kg m^2].
  const KCoefficients& k() const
  {
    return k_;
  }
  const Rig& rig() const
  {
    return rig_;
  }
  InertiaMode mode() const
  {
    return mode_;
  }
  double rotorInertia() const
  {
    return rotor_inertia_;
  }
  /// Limits of arm i (0 = arm1 = psi1, 1 = arm2 = psi2) from the URDF.
  const JointLimits& limit(int i) const
  {
    return limits_[i];
  }
  /// sum_i m_i x_i (pinned about the pivot) as weights (s1, s2, s3) on e(theta_i) [kg m].
  const Vec3& comWeights() const
  {
    return s_;
  }

private:
  Rig rig_;
  InertiaMode mode_;
  double rotor_inertia_;
  KCoefficients k_;
  Mat3 c0_, c1_, c2_, c12_;  // Mq = c0 + c1 cos psi1 + c2 cos psi2 + c12 cos(psi1 - psi2)
  Vec3 s_;
  std::array<JointLimits, 2> limits_;
};

/// theta = S q for q = (psi3, psi1, psi2), theta = (theta1, theta2, theta3).
Mat3 shapeSelection();

}  // namespace skater_description
